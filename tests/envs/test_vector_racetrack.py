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
    with pytest.raises(ValueError, match="rays_see: expected a tuple of one or more kinds"):
        VectorRaceTrack(2, rays_see=("walls", "trees"))


def test_same_seed_same_vector_run_bit_for_bit():
    def run(seed):
        envs = VectorRaceTrack(3, track="unseen", max_episode_steps=50)
        out = [envs.reset(seed=seed)[0]]
        rng = np.random.default_rng(0)
        for _ in range(60):
            step = envs.step(np.clip(rng.normal(0.5, 0.5, (3, 2)), -1, 1))
            out += [np.asarray(x, dtype=float) for x in step[:4]]
        return np.concatenate([o.ravel() for o in out])

    assert run(5).tobytes() == run(5).tobytes()
    assert run(5).tobytes() != run(6).tobytes()  # the tracks drawn differ


def test_configure_switches_the_lesson_of_every_car():
    from tinyrl.envs.race_cars import LESSONS

    envs = VectorRaceTrack(2, track="track1")
    envs.reset(seed=0)
    box = envs.cars.tracks[0].obstacle_squares[0]
    envs.cars.x[0], envs.cars.y[0], envs.cars.heading[0] = box[:, 0].min() - 1.0, 2.0, 0.0
    envs.configure(rays_see=LESSONS[0][0], collide_with=LESSONS[0][1])
    assert envs.cars.sense()[0][0, 0] == 20.0  # the obstacle is invisible
    envs.configure(rays_see=LESSONS[2][0], collide_with=LESSONS[2][1])
    assert envs.cars.sense()[0][0, 0] == pytest.approx(1.0)
    assert envs.cars.with_cars  # and the two cars now see each other


@pytest.mark.parametrize("see", [("walls", "obstacles"), ("walls", "obstacles", "cars")])
def test_sensing_some_cars_gives_their_rows_of_sensing_all(see):
    cars = RaceCars([get_track("track1"), get_track("random2")], 5, rays_see=see)
    for i in range(5):
        cars.place(i, i % 2, 0, slot=i)
    for first_all in (True, False):  # the walls looked up in move() serve the first sense
        cars.move(np.full(5, 0.5), np.linspace(-0.5, 0.5, 5))
        if first_all:
            obs_all, nearest_all = cars.sense()
            obs, nearest = cars.sense(np.array([3, 1]))
        else:
            obs, nearest = cars.sense(np.array([3, 1]))
            obs_all, nearest_all = cars.sense()
        np.testing.assert_array_equal(obs, obs_all[[3, 1]])
        np.testing.assert_array_equal(nearest, nearest_all[[3, 1]])


def test_render_gives_one_frame_per_copy():
    envs = VectorRaceTrack(2, track=["track1", "random3"], render_mode="rgb_array")
    with pytest.raises(ValueError, match="call reset"):
        envs.render()
    envs.reset(seed=0)
    frames = envs.render()
    assert len(frames) == 2 and all(f.shape == (400, 400, 3) for f in frames)
    assert VectorRaceTrack(1).render() is None  # no render_mode


def test_vector_copies_that_lap_and_crash_in_one_step_start_a_fresh_lap():
    envs = VectorRaceTrack(2, track="track1")  # respawn="checkpoint"
    envs.reset(seed=0)
    envs.cars.next_gate[0] = 12  # 16a's crash: gate 12 does not exist on track1 (0..11)
    envs.cars.x[0], envs.cars.y[0], envs.cars.heading[0] = -0.5, 2.8, 0.0
    _, reward, terminated, _, info = envs.step(np.array([[1.0, 0.0], [0.0, 0.0]]))
    assert info["lap"][0] and info["crash"][0] and terminated.tolist() == [True, False]
    assert envs.cars.next_gate[0] == 1 and envs.cars.x[0] == 0.0


def test_a_car_put_back_does_not_land_on_another():
    cars = {
        "rays_see": ("walls", "obstacles", "cars"),
        "collide_with": ("walls", "obstacles", "cars"),
    }
    envs = VectorRaceTrack(3, track="track1", **cars)
    envs.reset(seed=0)
    gaps = np.hypot(*(envs.cars.x[:, None] - envs.cars.x, envs.cars.y[:, None] - envs.cars.y))
    assert gaps[np.triu_indices(3, 1)].min() >= 4.0  # the starting grid
    envs.cars.next_gate[:] = 3  # all past checkpoint 2; car 1 waits on its spot
    envs.cars.place(1, 0, 2)
    envs.cars.place_clear(0, 0, 2)  # car 0 put back at checkpoint 2: taken, so behind it
    assert np.hypot(envs.cars.x[0] - envs.cars.x[1], envs.cars.y[0] - envs.cars.y[1]) >= 4.0
