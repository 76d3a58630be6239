"""RaceTrack: hand-computed ray readings, the reward, laps, respawn, seeding, bad input."""

import math

import numpy as np
import pytest

from tinyrl.envs import RaceTrack, make
from tinyrl.envs.race_cars import RAY_ANGLES_DEG, RaceCars
from tinyrl.envs.race_driver import CentreLineDriver
from tinyrl.envs.raycast import cast_rays, cast_rays_loop
from tinyrl.envs.tracks import SEEN, TRACK_NAMES, UNSEEN, Track, get_track, track_from_pieces


def _place(env, x, y, heading):
    cars = env.unwrapped.cars
    cars.x[0], cars.y[0], cars.heading[0] = x, y, heading
    return cars.sense()[0][0]


def test_ray_readings_equal_hand_computed_ones_on_track1():
    # track1 starts with a straight from (0, 0) along +x: walls at y = +4 and y = -4, and an
    # obstacle square (side 1.2) centred 2 left of the centre line near x = 30.
    env = RaceTrack(track="track1")
    env.reset(seed=0)
    obs = _place(env, 20.0, 0.0, 0.0)
    box = env.track.obstacle_squares[0]
    near_face = box[:, 0].min()  # x of the obstacle's face towards the car
    assert 1.4 - 1e-9 <= box[:, 1].min() and box[:, 1].max() <= 2.6 + 1e-9
    side = {a: 4 / math.sin(math.radians(abs(a))) for a in (20, 45, 90, 135, 160)}
    expected = {
        0: 20.0,  # along y = 0: the next wall is beyond 20
        10: 20.0,  # 4 / sin 10 = 23.0 > 20
        170: 20.0,
        180: 20.0,
        -170: 20.0,
        -10: (near_face - 20) / math.cos(math.radians(10)),  # hits the obstacle's face
        **{a: side[a] for a in side},
        **{-a: side[a] for a in side},
    }
    for k, angle in enumerate(RAY_ANGLES_DEG):
        assert obs[k] == pytest.approx(expected[int(angle)], abs=1e-9), f"ray at {angle}"
    # the loop reference agrees on the same scene
    cars = env.cars
    loop = cast_rays_loop(
        np.array([[20.0, 0.0]]), -np.radians(RAY_ANGLES_DEG)[None], env.track.segments, 20.0
    )
    np.testing.assert_allclose(obs, loop[0], rtol=0, atol=1e-12)
    assert cars.sense()[1][0] == pytest.approx(4.0)


def test_cast_rays_equals_the_python_loop_on_random_scenes():
    rng = np.random.default_rng(1)
    readings = []
    for _ in range(5):
        origins = rng.uniform(-10, 10, (3, 2))
        angles = rng.uniform(-np.pi, np.pi, (3, 7))
        segments = rng.uniform(-30, 30, (12, 4))
        ignore = rng.random((3, 12)) < 0.2
        fast = cast_rays(origins, angles, segments, 20.0, ignore=ignore)
        np.testing.assert_allclose(
            fast, cast_rays_loop(origins, angles, segments, 20.0, ignore=ignore), atol=1e-12
        )
        readings.append(fast)
    readings = np.concatenate(readings)
    assert (readings < 20).sum() > 20 and (readings == 20).sum() > 5  # hits and misses


def test_reward_and_termination_follow_the_thesis():
    env = RaceTrack(track="track1", respawn="start")
    env.reset(seed=0)
    _, reward, terminated, _, info = env.step(np.array([0.6, 0.0]))
    assert reward == pytest.approx(0.005 * 0.6) and not terminated
    _, reward, _, _, _ = env.step(np.array([-1.0, 0.0]))
    assert reward == 0.0  # no reward for braking or reversing
    # drive straight into the left wall: -0.5 and the end (the reading drops below 1.3)
    _place(env, 10.0, 2.0, math.pi / 2)
    _, reward, terminated, _, info = env.step(np.array([0.1, 0.0]))
    assert not terminated  # 1.9 from the wall
    _, reward, terminated, _, info = env.step(np.array([1.0, 0.0]))
    assert terminated and info["crash"] and reward == pytest.approx(-0.5 + 0.005)


def test_checkpoint_and_lap_rewards_add_up():
    env = RaceTrack(track="track1", respawn="start")
    env.reset(seed=0)
    driver, throttle_reward, total, checkpoints = CentreLineDriver(), 0.0, 0.0, 0
    for _ in range(400):
        action = driver.act_env(env)
        _, r, terminated, _, info = env.step(action)
        throttle_reward += 0.005 * max(action[0], 0.0)
        total += r
        checkpoints += info["checkpoint"]
        if terminated:
            break
    assert info["lap"] and checkpoints == 11
    assert total == pytest.approx(throttle_reward + 0.1 * 11 + 1.0)


def test_a_crash_respawns_at_the_last_checkpoint_with_the_progress_kept():
    env = RaceTrack(track="track1")  # respawn="checkpoint", the thesis's training
    env.reset(seed=0)
    driver = CentreLineDriver()
    for _ in range(60):  # past 3 checkpoints (one every ~16.3)
        env.step(driver.act_env(env))
    progress = env.cars.progress()[0]
    assert progress == pytest.approx(3 / 12)
    _place(env, env.cars.x[0], env.cars.y[0], env.cars.heading[0] + math.pi / 2)
    for _ in range(10):
        *_, terminated, _, info = env.step(np.array([1.0, 0.0]))
        if terminated:
            break
    assert info["crash"]
    _, info = env.reset()
    track = env.track
    assert info["progress"] == pytest.approx(progress)
    np.testing.assert_allclose([env.cars.x[0], env.cars.y[0]], track.points[track.gate_index[3]])
    _, info = env.reset(seed=0)  # a seeded reset starts a fresh lap
    assert info["progress"] == 0.0 and env.cars.x[0] == 0.0


def test_the_scripted_driver_completes_a_lap_of_every_seen_and_unseen_track():
    tracks = [get_track(name) for name in SEEN + UNSEEN]  # all 13, one car on each, at once
    cars, driver = RaceCars(tracks, len(tracks)), CentreLineDriver()
    for i in range(len(tracks)):
        cars.place(i, i, 0)
    laps, crashes = np.zeros(len(tracks), bool), np.zeros(len(tracks), bool)
    for _ in range(500):  # the longest lap (track3, 383 long) takes ~400 steps
        actions = np.array(
            [
                driver.act_pose(t, x, y, h)
                for t, x, y, h in zip(tracks, cars.x, cars.y, cars.heading)
            ]
        )
        _, lap, crossed_wall = cars.move(actions[:, 0], actions[:, 1])
        crashes |= crossed_wall | (cars.sense()[1] < 1.3)
        laps |= lap
    assert laps.all() and not crashes.any(), [t.name for t, ok in zip(tracks, laps) if not ok]


def test_same_seed_same_run_bit_for_bit():
    def run(seed):
        env = make("RaceTrack-v0", track="seen")
        obs, _ = env.reset(seed=seed)
        env.action_space.seed(seed)
        trace = [obs]
        for _ in range(80):
            obs, r, terminated, truncated, _ = env.step(env.action_space.sample() * [1, 0.3])
            trace += [obs, np.array(r)]
            if terminated:
                obs, _ = env.reset()
                trace.append(obs)
        return np.concatenate([np.ravel(t) for t in trace])

    a, b = run(3), run(3)
    assert a.tobytes() == b.tobytes()
    assert run(4).tobytes() != a.tobytes()


def test_seen_and_unseen_tracks_are_disjoint_and_cover_all():
    assert not set(SEEN) & set(UNSEEN)
    assert set(SEEN) | set(UNSEEN) == set(TRACK_NAMES) and len(TRACK_NAMES) == 13
    assert get_track("track2").n_checkpoints == 17


def test_other_cars_are_seen_only_when_asked():
    track = get_track("track1")
    for see, expected in [(("walls", "obstacles", "cars"), 4.0), (("walls",), 20.0)]:
        cars = RaceCars([track], 2, rays_see=see)
        cars.x[:], cars.y[:], cars.heading[:] = [10.0, 15.0], [0.0, 0.0], [0.0, 0.0]
        obs, nearest = cars.sense()
        assert obs[0, 0] == pytest.approx(expected)  # car 1's rear is 5 - 1 = 4 ahead
        assert obs[1, 8] == pytest.approx(expected)  # car 0's front is 4 behind car 1
        assert nearest[0] == pytest.approx(4.0)  # both collide by default


# --- bad input --------------------------------------------------------------------------


@pytest.mark.parametrize(
    "action, match",
    [
        (np.zeros(3), r"action: expected an array of numbers of shape \(2,\)"),
        (np.array([np.nan, 0.0]), r"action: expected throttle and steering in \[-1, 1\]"),
        (np.array([0.0, 1.5]), r"in \[-1, 1\] \(bad entry at index \(1,\)\)"),
        (["a", "b"], r"action: expected an array of numbers"),
        (0.5, r"action: expected an array of numbers of shape \(2,\)"),
    ],
)
def test_bad_actions_are_refused_naming_the_argument(action, match):
    env = RaceTrack()
    env.reset(seed=0)
    with pytest.raises(ValueError, match=match):
        env.step(action)


def test_a_track_that_does_not_close_is_refused():
    with pytest.raises(ValueError, match=r"centre: expected a closed loop .* gap of 10"):
        Track("open", [[0, 0], [10, 0], [10, 10], [0, 10], [0, 10]], n_checkpoints=3)
    with pytest.raises(ValueError, match=r"pieces: expected pieces that close the loop"):
        track_from_pieces("open", [("S", 40), ("L", 90, 10), ("S", 20)], n_checkpoints=3)
    with pytest.raises(ValueError, match=r"centre: expected bends of radius > the half width 4"):
        track_from_pieces(
            "tight", [("S", 20), ("L", 180, 2), ("S", 20), ("L", 180, 2)], n_checkpoints=3
        )


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"track": "track9"}, r"track: expected one of track1"),
        ({"track": []}, r"track: expected at least one track"),
        ({"rays_see": "walls"}, r"rays_see: expected a tuple of one or more kinds"),
        ({"rays_see": ()}, r"rays_see: expected a tuple of one or more kinds"),
        ({"rays_see": None}, r"rays_see: expected a tuple of one or more kinds"),
        ({"collide_with": ("walls", "trees")}, r"collide_with: expected a tuple of kinds"),
        ({"collide_with": None}, r"collide_with: expected a tuple of kinds"),
        ({"respawn": "random"}, r"respawn: expected one of"),
    ],
)
def test_bad_constructor_arguments_name_the_argument(kwargs, match):
    with pytest.raises(ValueError, match=match):
        RaceTrack(**kwargs)


def test_bad_track_arguments_name_the_argument():
    pieces = [("S", 40), ("L", 90, 14), ("S", 14), ("L", 90, 14)] * 2
    with pytest.raises(ValueError, match=r"obstacles: expected a sequence of \(arclength, side\)"):
        track_from_pieces("t", pieces, n_checkpoints=5, obstacles=[5])
    with pytest.raises(ValueError, match=r"obstacles: expected pairs .* side \+1 or -1"):
        track_from_pieces("t", pieces, n_checkpoints=5, obstacles=[(5, 0.5)])
    with pytest.raises(ValueError, match=r"n_checkpoints: expected at most 96 on a track"):
        track_from_pieces("t", pieces, n_checkpoints=500)
    with pytest.raises(ValueError, match=r"pieces: expected pieces \('S', length\)"):
        track_from_pieces("t", [("U", 3)], n_checkpoints=5)


def test_a_car_that_collides_with_nothing_never_crashes():
    env = RaceTrack(collide_with=())
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    for _ in range(300):
        obs, reward, terminated, truncated, info = env.step(rng.uniform(-1, 1, size=2))
        assert not terminated and np.isfinite(obs).all()
        if truncated:
            env.reset()


def test_a_bool_action_is_refused():
    env = RaceTrack()
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"action: expected an array of numbers"):
        env.step(np.array([True, False]))


def test_the_thesis_lessons_switch_what_is_seen_and_what_crashes():
    from tinyrl.envs.race_cars import LESSONS

    env = RaceTrack(track="track1")
    env.reset(seed=0)
    box = env.track.obstacle_squares[0]  # the first obstacle, 2 left of the centre line
    facing = (box[:, 0].min() - 1.0, box[:, 1].mean(), 0.0)  # 1.0 before its face
    readings = {}
    for lesson, (see, collide) in LESSONS.items():
        env.configure(rays_see=see, collide_with=collide)
        readings[lesson] = _place(env, *facing)[0]
        _, _, terminated, _, info = env.step(np.array([0.0, 0.0]))
        assert terminated == (lesson > 0) and info["crash"] == (lesson > 0)
        env.reset(seed=0)
    assert readings[0] == 20.0  # lesson 0: the rays pass through obstacles
    assert readings[1] == readings[2] == pytest.approx(1.0)


def test_a_checkpoint_crossed_backwards_does_not_count():
    env = RaceTrack(track="track1", respawn="start")
    env.reset(seed=0)
    gate = env.track.points[env.track.gate_index[1]]  # checkpoint 1, on the first straight
    _place(env, gate[0] + 0.5, 0.0, 0.0)  # just past it, facing along the road
    _, reward, _, _, info = env.step(np.array([-1.0, 0.0]))  # reverse through it
    assert not info["checkpoint"] and reward == 0.0
    _, reward, _, _, info = env.step(np.array([1.0, 0.0]))  # and forward again
    assert info["checkpoint"] and reward == pytest.approx(0.105)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"track": "seen", "render_mode": "rgb_array"},
        {"track": "random8", "respawn": "start", "rays_see": ("walls",)},
    ],
)
def test_variants_pass_tinyrl_and_gymnasium_check_env(kwargs):
    from tinyrl.envs import check_env

    check_env(RaceTrack(**kwargs))
    gymnasium = pytest.importorskip("gymnasium")
    from gymnasium.utils.env_checker import check_env as gymnasium_check_env

    from tinyrl.gym import GymnasiumEnv

    gymnasium_check_env(GymnasiumEnv(RaceTrack(**kwargs)), skip_render_check=True)
    assert gymnasium  # imported for the skip


def test_generated_tracks_are_fixed_by_the_seed():
    from tinyrl.envs.track_generator import generate_track

    a, b, c = generate_track(11), generate_track(11), generate_track(12)
    assert np.array_equal(a.segments, b.segments)
    assert a.segments.shape != c.segments.shape or not np.array_equal(a.segments, c.segments)
    with pytest.raises(ValueError, match=r"seed: expected an int >= 0"):
        generate_track(-1)
    with pytest.raises(ValueError, match=r"n_cells: expected an int >= 2"):
        generate_track(1, n_cells=1)


def test_a_lap_finished_in_the_step_of_a_crash_counts_and_starts_a_fresh_lap():
    env = RaceTrack(track="track1")  # respawn="checkpoint"
    env.reset(seed=0)
    env.cars.next_gate[0] = 12  # every checkpoint passed: the start line is next
    _place(env, -0.5, 2.8, 0.0)  # 1.2 from the wall after the step, across the line
    _, reward, terminated, _, info = env.step(np.array([1.0, 0.0]))
    assert info["lap"] and info["crash"] and reward == pytest.approx(1.0 - 0.5 + 0.005)
    _, info = env.reset()
    assert info["progress"] == 0.0 and env.cars.x[0] == 0.0  # not back at a checkpoint
