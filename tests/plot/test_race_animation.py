"""A lap of RaceTrack as an animation: frames with the car and its rays, via tinyrl.plot."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from tinyrl.envs import RaceTrack
from tinyrl.envs.race_driver import CentreLineDriver
from tinyrl.envs.race_rendering import RAY, track_image
from tinyrl.plot.animation import animate, record_episode


def test_an_episode_of_the_scripted_driver_animates():
    env = RaceTrack(track="track2", render_mode="rgb_array")
    driver = CentreLineDriver()
    episode = record_episode(env, lambda obs: driver.act_env(env), seed=0, max_steps=12)
    assert episode.frames.shape == (13, 400, 400, 3) and episode.frames.dtype == np.uint8
    assert not np.array_equal(episode.frames[0], episode.frames[-1])  # the car moved
    rays = np.all(episode.frames[0] == RAY, axis=-1)
    assert rays.sum() > 100  # the 16 rays are drawn
    assert not np.all(track_image(env.track) == RAY, axis=-1).any()  # not part of the track
    anim = animate(episode, max_frames=5, width=1.0, dpi=20)
    assert "frames[4]" in anim.to_jshtml()
    plt.close("all")
