"""VectorRaceTrack: equals N single RaceTracks, the grid speed-up equals the plain casting,
SAME_STEP autoreset, gymnasium's vector envs, multi-car races, bad input."""

import numpy as np
import pytest

from tinyrl.envs import AutoresetMode, RaceTrack, SyncVectorEnv, VectorRaceTrack
from tinyrl.envs.race_cars import RaceCars
from tinyrl.envs.race_driver import CentreLineDriver
from tinyrl.envs.tracks import SEEN, get_track

GHOSTS = {"rays_see": ("walls", "obstacles"), "collide_with": ("walls", "obstacles")}


def _noisy_driver_actions(envs, rng, noise):
    driver = CentreLineDriver()
    actions = np.array([driver.act_env(envs, i) for i in range(envs.num_envs)])
    if noise == 0:
        return actions
    return np.clip(actions + rng.normal(0, noise, actions.shape), -1, 1)


def test_the_vector_env_equals_single_envs_stepped_one_by_one():
    n = 3
    batched = VectorRaceTrack(n, track="track2", max_episode_steps=120)
    singles = SyncVectorEnv(
        [lambda: _limited(RaceTrack(track="track2", **GHOSTS), 120) for _ in range(n)],
        autoreset_mode=AutoresetMode.SAME_STEP,
    )
    a, b = batched.reset(seed=0)[0], singles.reset(seed=0)[0]
    np.testing.assert_array_equal(a, b)
    rng = np.random.default_rng(0)
    ended = {"crash": 0, "lap": 0, "truncated": 0}
    for t in range(200):
        actions = _noisy_driver_actions(batched, rng, 0.3)
        if t % 50 < 8:
            actions[0] = [1.0, 1.0]  # a full-lock circle (radius 5.7) hits a wall
        out_a, out_b = batched.step(actions), singles.step(actions)
        for x, y in zip(out_a[:4], out_b[:4]):
            np.testing.assert_array_equal(x, y)
        if "_final_obs" in out_a[4]:
            mask = out_a[4]["_final_obs"]
            np.testing.assert_array_equal(mask, out_b[4]["_final_obs"])
            np.testing.assert_array_equal(
                out_a[4]["final_obs"][mask], np.stack(out_b[4]["final_obs"][mask])
            )
        ended["crash"] += out_a[4]["crash"].sum()
        ended["lap"] += out_a[4]["lap"].sum()
        ended["truncated"] += out_a[3].sum()
    assert ended["crash"] > 0 and ended["truncated"] > 0, ended  # every kind of ending met


def _limited(env, steps):
    from tinyrl.envs import TimeLimit

    return TimeLimit(env, steps)


def test_the_grid_lookup_gives_the_plain_readings_bit_for_bit():
    tracks = [get_track(name) for name in SEEN[:4]]
    rng = np.random.default_rng(1)
    fast = RaceCars(tracks, 6)  # every kind seen and collided with
    plain = RaceCars(tracks, 6, fast=False)
    for cars in (fast, plain):
        for i in range(6):
            cars.place(i, i % 2, int(rng.integers(3)) if cars is fast else 0, slot=i)
    plain.x[:], plain.y[:], plain.heading[:] = fast.x, fast.y, fast.heading
    plain.track_id[:] = fast.track_id
    plain.x[5] = fast.x[5] = 1e4  # a car far outside the map sees nothing
    for _ in range(150):
        throttle, steer = rng.uniform(-1, 1, 6), rng.uniform(-1, 1, 6)
        out_fast, out_plain = fast.move(throttle, steer), plain.move(throttle, steer)
        for x, y in zip(out_fast, out_plain):
            np.testing.assert_array_equal(x, y)
        np.testing.assert_array_equal(fast.distances(), plain.distances())
    assert (fast.distances() < 20).any() and (fast.distances()[5] == 20).all()


def test_same_step_autoreset_returns_the_final_observation():
    envs = VectorRaceTrack(2, track="track1", respawn="start")
    assert envs.metadata["autoreset_mode"] == AutoresetMode.SAME_STEP
    envs.reset(seed=0)
    envs.cars.heading[0] += np.pi / 2  # car 0 faces the left wall, 4 away
    for _ in range(4):
        obs, reward, terminated, truncated, info = envs.step(np.array([[1.0, 0], [0.5, 0]]))
        if terminated[0]:
            break
    assert terminated.tolist() == [True, False] and reward[0] == pytest.approx(-0.495)
    assert info["_final_obs"].tolist() == [True, False]
    assert info["final_obs"][0].min() < 1.3  # the crash, seen in the last observation
    assert obs[0].min() > 1.3 and envs.cars.x[0] == 0.0  # a fresh start at the line


def test_gymnasium_sync_and_async_vector_envs_run_racetrack():
    gymnasium = pytest.importorskip("gymnasium")
    import tinyrl.gym

    gymnasium.register_envs(tinyrl.gym)
    envs = gymnasium.vector.SyncVectorEnv(
        [lambda: gymnasium.make("tinyrl/RaceTrack-v0") for _ in range(2)],
        autoreset_mode=gymnasium.vector.AutoresetMode.SAME_STEP,
    )
    obs, _ = envs.reset(seed=0)
    assert obs.shape == (2, 16)
    obs, reward, terminated, truncated, info = envs.step(np.tile([0.5, 0.1], (2, 1)))
    assert reward == pytest.approx([0.0025, 0.0025]) and obs.dtype == np.float32
    envs.close()


def test_cars_on_one_track_race_from_a_grid_and_see_each_other():
    cars = {
        "rays_see": ("walls", "obstacles", "cars"),
        "collide_with": ("walls", "obstacles", "cars"),
    }
    envs = VectorRaceTrack(4, track="track1", **cars)
    obs, _ = envs.reset(seed=0)
    assert obs.min() > 1.3  # nobody starts in a crash
    alone = VectorRaceTrack(4, track="track1", **GHOSTS).reset(seed=0)[0]
    assert (obs < alone).any()  # the other cars show up in the rays
    _, _, terminated, _, _ = envs.step(np.zeros((4, 2)))
    assert not terminated.any()  # standing on the grid is safe
    # The scripted driver ignores other cars: all four steer onto one line and collide.
    per_kind_before = None
    for _ in range(30):
        per_kind_before = envs.cars.distances()
        _, _, terminated, _, info = envs.step(_noisy_driver_actions(envs, None, 0.0))
        if terminated.any():
            break
    assert info["crash"].any()
    car_near = per_kind_before[:, :, 2].min(axis=1)  # readings of the cars, before the crash
    assert car_near[info["crash"]].max() < 3.0


@pytest.mark.parametrize(
    "actions, match",
    [
        (np.zeros((2, 3)), r"actions: expected an array of numbers of shape \(2, 2\)"),
        (np.zeros(2), r"actions: expected an array of numbers of shape \(2, 2\)"),
        (np.array([[0.0, 0.0], [np.nan, 0.0]]), r"actions: expected throttle and steering"),
    ],
)
def test_bad_actions_are_refused(actions, match):
    envs = VectorRaceTrack(2)
    envs.reset(seed=0)
    with pytest.raises(ValueError, match=match):
        envs.step(actions)


def test_bad_arguments_name_the_argument():
    with pytest.raises(ValueError, match="num_envs: expected an int >= 1"):
        VectorRaceTrack(0)
    with pytest.raises(ValueError, match="rays_see: expected a tuple of kinds"):
        VectorRaceTrack(2, rays_see=("walls", "trees"))
