"""Demonstrations: recording any driver, the .npz round trip without pickle, bad files."""

import inspect

import numpy as np
import pytest

from tinyrl.agents.demonstrations import (
    Demonstrations,
    check_fits,
    load_demonstrations,
    record_demonstrations,
)
from tinyrl.envs import RaceTrack, make
from tinyrl.envs.spaces import Box


@pytest.fixture(scope="module")
def expert():
    return record_demonstrations(laps=2)


def test_the_default_is_the_thesis_recording():
    """7 laps of the first generated track by the scripted expert."""
    defaults = inspect.signature(record_demonstrations).parameters
    assert defaults["laps"].default == 7 and defaults["track"].default == "random1"
    assert defaults["driver"].default is None  # None: CentreLineDriver


def test_the_expert_drives_the_laps_asked(expert):
    assert expert.laps == 2 and expert.track == "random1"
    assert expert.observations.shape == (len(expert), 16)
    assert expert.actions.shape == (len(expert), 2)
    assert expert.observations.dtype == np.float32 and expert.actions.dtype == np.float64
    assert 300 < len(expert) < 1500  # two laps of random1 (about 320 steps each)
    assert np.all(np.abs(expert.actions) <= 1.0)
    assert expert.actions[:, 0].mean() > 0.5  # it drives forward, mostly fast


def test_the_recording_is_what_the_env_saw():
    """Replaying the recorded actions from the same reset gives the recorded observations."""
    demos = record_demonstrations(laps=1, track="track1")
    env = RaceTrack(track="track1")
    obs, _ = env.reset(seed=0)
    for t in range(50):
        np.testing.assert_array_equal(obs, demos.observations[t])
        obs, *_ = env.step(demos.actions[t])


def test_any_driver_a_callable_and_its_crashes():
    """A driver that steers into the wall crashes, restarts, and every step is recorded."""
    demos = record_demonstrations(lambda obs: np.array([1.0, 1.0]), laps=1, max_steps=200)
    assert len(demos) == 200 and demos.laps == 0
    np.testing.assert_array_equal(demos.actions, np.tile([1.0, 1.0], (200, 1)))


def test_actions_are_clipped_to_the_bounds():
    demos = record_demonstrations(lambda obs: np.array([3.0, -2.0]), laps=1, max_steps=5)
    np.testing.assert_array_equal(demos.actions, np.tile([1.0, -1.0], (5, 1)))


def test_round_trip_without_pickle(expert, tmp_path):
    path = tmp_path / "expert.npz"
    expert.save(path)
    with np.load(path, allow_pickle=False) as data:  # every array loads without pickle
        assert all(data[key].dtype != object for key in data.files)
    back = load_demonstrations(path, env=make("RaceTrack-v0"))
    np.testing.assert_array_equal(back.observations, expert.observations)
    np.testing.assert_array_equal(back.actions, expert.actions)
    assert (back.track, back.laps) == (expert.track, expert.laps)


def test_demonstrations_of_another_env_are_refused(tmp_path):
    path = tmp_path / "cartpole.npz"
    Demonstrations(np.zeros((5, 4), np.float32), np.zeros((5, 2))).save(path)
    with pytest.raises(ValueError, match=r"path: expected observations of shape \(n, 16\)"):
        load_demonstrations(path, env=RaceTrack())
    load_demonstrations(path)  # without an env nothing is compared
    env = RaceTrack()
    bad = Demonstrations(np.zeros((5, 16), np.float32), np.zeros((5, 3)))
    with pytest.raises(ValueError, match=r"demonstrations: expected actions of shape \(n, 2\)"):
        check_fits("demonstrations", bad, env.observation_space, env.action_space)
    empty = Demonstrations(np.zeros((0, 16), np.float32), np.zeros((0, 2)))
    with pytest.raises(ValueError, match="demonstrations: expected at least one pair"):
        check_fits("demonstrations", empty, env.observation_space, env.action_space)
    outside = Demonstrations(np.zeros((5, 16), np.float32), np.full((5, 2), 1.5))
    with pytest.raises(ValueError, match=r"demonstrations: expected actions inside"):
        check_fits("demonstrations", outside, env.observation_space, env.action_space)
    with pytest.raises(TypeError, match="demonstrations: expected a Demonstrations"):
        check_fits("demonstrations", np.zeros((5, 18)), Box(0, 1, (16,)), env.action_space)


def test_bad_files_are_refused_naming_path(tmp_path):
    pickled = tmp_path / "pickled.npz"
    np.savez(pickled, observations=np.array([{"a": 1}], dtype=object), format="x")
    with pytest.raises(ValueError, match="path: expected an .npz of demonstrations"):
        load_demonstrations(pickled)
    other = tmp_path / "other.npz"
    np.savez(other, observations=np.zeros((3, 16)))
    with pytest.raises(ValueError, match="path: expected an .npz written by Demonstrations"):
        load_demonstrations(other)
    single = tmp_path / "single.npy"
    np.save(single, np.zeros(3))
    with pytest.raises(ValueError, match="path: expected an .npz written by Demonstrations"):
        load_demonstrations(single)
    text = tmp_path / "notes.txt"
    text.write_text("not numbers")
    with pytest.raises(ValueError, match="path: expected an .npz of demonstrations"):
        load_demonstrations(text)
    nan = tmp_path / "nan.npz"
    Demonstrations(np.full((2, 16), np.nan, np.float32), np.zeros((2, 2))).save(nan)
    with pytest.raises(ValueError, match="path: observations: expected finite values"):
        load_demonstrations(nan)
    ragged = tmp_path / "ragged.npz"
    Demonstrations(np.zeros((3, 16), np.float32), np.zeros((2, 2))).save(ragged)
    with pytest.raises(ValueError, match="path: expected as many actions as observations"):
        load_demonstrations(ragged)
    with pytest.raises(TypeError, match="path: expected a file name"):
        load_demonstrations(3)


def test_a_file_missing_arrays_is_refused(tmp_path):
    path = tmp_path / "partial.npz"
    np.savez(path, observations=np.zeros((3, 16)), format="tinyrl-demonstrations-1")
    with pytest.raises(ValueError, match=r"path: expected the arrays .* \(missing \['actions'"):
        load_demonstrations(path)


def test_noise_moves_the_car_but_not_the_labels():
    """With noise the env gets a perturbed action; the pair keeps the expert's own."""
    from tinyrl.envs.race_driver import CentreLineDriver

    plain = record_demonstrations(laps=1, track="track1", max_steps=60)
    noisy = record_demonstrations(laps=1, track="track1", max_steps=60, noise=0.3, seed=0)
    np.testing.assert_array_equal(plain.observations[0], noisy.observations[0])
    assert not np.array_equal(plain.observations[30], noisy.observations[30])
    env = RaceTrack(track="track1")  # each label is what the expert does in that state
    env.reset(seed=0)
    driver = CentreLineDriver()
    assert np.all(np.abs(noisy.actions) <= 1.0) and np.all(noisy.actions[:, 0] > 0.15)
    np.testing.assert_allclose(noisy.actions[0], driver.act_env(env))
    with pytest.raises(ValueError, match="noise: expected"):
        record_demonstrations(laps=1, noise=-0.1)
