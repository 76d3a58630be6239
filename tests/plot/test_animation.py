"""tinyrl.plot.animation: recording follows the episode; players stay small."""

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from tinyrl.plot.animation import animate, frame_strip, record_episode, show_animation


class Corridor:
    """A 1-D corridor of 5 cells drawn as a 4x10 image; action 1 moves right, 0 left."""

    def __init__(self, render_mode="rgb_array"):
        self.render_mode = render_mode

    def reset(self, seed=None, options=None):
        self.x = 0
        return self.x, {}

    def step(self, action):
        self.x = max(0, self.x + (1 if action == 1 else -1))
        return self.x, 1.0, self.x == 4, False, {}

    def render(self):
        frame = np.zeros((4, 10, 3), dtype=np.uint8)
        frame[:, 2 * self.x : 2 * self.x + 2] = 255
        return frame


class AlwaysRight:
    def act(self, obs, explore=True):
        assert explore is False, "recording must use the greedy policy"
        return 1


def test_record_episode_keeps_one_frame_per_step_plus_the_first():
    episode = record_episode(Corridor(), AlwaysRight())
    assert len(episode) == 4 and episode.terminated and not episode.truncated
    assert episode.frames.shape == (5, 4, 10, 3) and episode.total_reward == 4.0
    assert [int(f[0].argmax(axis=0)[0]) for f in episode.frames] == [0, 2, 4, 6, 8]


def test_record_episode_stops_at_max_steps_and_accepts_a_callable():
    episode = record_episode(Corridor(), lambda obs: 0, max_steps=3)
    assert len(episode) == 3 and not episode.terminated and not episode.truncated


def test_record_episode_needs_rgb_frames():
    with pytest.raises(ValueError, match="render_mode='rgb_array'.*got render_mode=None"):
        record_episode(Corridor(render_mode=None), AlwaysRight())
    with pytest.raises(TypeError, match="policy must be an agent"):
        record_episode(Corridor(), policy=3)


def test_animate_subsamples_to_max_frames_and_keeps_real_time():
    frames = np.zeros((250, 4, 6, 3), dtype=np.uint8)
    anim = animate(frames, fps=50, max_frames=50, width=1.0, dpi=20)
    html = anim.to_jshtml()
    assert "frames[49]" in html and "frames[50]" not in html  # 50 of 250 frames kept
    assert "slider_id, 100.0," in html  # 5 steps of 20 ms per frame
    player = show_animation(frames[:10], max_frames=10)
    assert "<script" in getattr(player, "data", player)
    plt.close("all")


def test_the_player_needs_nothing_from_the_network():
    html = show_animation(np.zeros((5, 4, 6, 3), dtype=np.uint8), max_frames=5)
    html = getattr(html, "data", html)
    assert "http://" not in html and "https://" not in html and 'class="fa' not in html
    for glyph in ("&#x25B6;", "||", "|&#x25C0;&#x25C0;", "&#x25B6;&#x25B6;|"):  # play, pause, ends
        assert glyph in html
    assert html.count("<button") == 9  # every control of matplotlib's player is still there
    plt.close("all")


def test_frame_strip_draws_first_and_last_frame():
    fig = frame_strip(np.zeros((10, 4, 6, 3), dtype=np.uint8), n=4)
    assert [ax.get_title() for ax in fig.axes] == ["step 0", "step 3", "step 6", "step 9"]
    with pytest.raises(ValueError, match=r"frames must have shape \(T, H, W, 3\)"):
        frame_strip(np.zeros((4, 6, 3)))
    plt.close("all")
