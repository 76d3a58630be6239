"""Behavioural cloning: the loss against the lecture's quadratic cost, shuffling, early
stopping, and a clone that drives a track it was shown."""

import numpy as np
import pytest

from tinyrl.agents import behavioural_cloning as bc_module
from tinyrl.agents.behavioural_cloning import (
    BehaviouralCloning,
    bc_loss,
    bc_loss_gradient,
)
from tinyrl.agents.demonstrations import Demonstrations, record_demonstrations
from tinyrl.agents.race_metrics import race_metrics
from tinyrl.envs import RaceTrack
from tinyrl.envs.spaces import Box, Discrete
from tinyrl.nn import losses

ENV = RaceTrack()


def spaces():
    return ENV.observation_space, ENV.action_space


def test_the_loss_is_the_lectures_quadratic_cost():
    rng = np.random.default_rng(0)
    pred, a = rng.normal(size=(7, 2)), rng.normal(size=(7, 2))
    value, grad = losses.quadratic.value_and_gradient(pred, a)
    assert bc_loss(pred, a) == pytest.approx(value)
    np.testing.assert_allclose(bc_loss_gradient(pred, a), grad)
    eps, d = 1e-6, np.zeros_like(pred)  # finite differences
    d[3, 1] = eps
    numeric = (bc_loss(pred + d, a) - bc_loss(pred - d, a)) / (2 * eps)
    assert bc_loss_gradient(pred, a)[3, 1] == pytest.approx(numeric, rel=1e-6)


def toy_demonstrations(n=400, seed=0):
    """Actions a known smooth function of the observation: a = tanh(W s)."""
    rng = np.random.default_rng(seed)
    obs = rng.uniform(0, 20, size=(n, 16)).astype(np.float32)
    W = rng.normal(size=(16, 2)) / 20
    return Demonstrations(obs, np.tanh((obs - 10) @ W))


def test_fit_learns_a_known_function_and_keeps_the_best_epoch():
    demos = toy_demonstrations()
    bc = BehaviouralCloning(*spaces(), hidden=(32,), epochs=300, patience=5, seed=0)
    before = bc_loss(bc.act_batch(demos.observations), demos.actions)
    history = bc.fit(demos)
    n_val = 80  # the last 20 %, a block
    val_obs = bc._inputs(demos.observations[-n_val:])  # standardised, as the net sees them
    after = bc_loss(bc.net.forward(val_obs), demos.actions[-n_val:])  # unclipped, as fitted
    assert after < 0.05 * before
    assert after == pytest.approx(min(history.val_loss), rel=1e-9)  # the best weights kept
    assert history.val_loss[history.best_epoch - 1] == min(history.val_loss)
    assert len(history.train_loss) == len(history.val_loss) <= 300


def test_early_stopping_stops_when_validation_stops_improving():
    """Labels that are noise: the validation loss cannot keep falling, so training stops."""
    rng = np.random.default_rng(1)
    demos = Demonstrations(
        rng.uniform(0, 20, (300, 16)).astype(np.float32), rng.uniform(-1, 1, (300, 2))
    )
    bc = BehaviouralCloning(*spaces(), hidden=(64,), epochs=500, patience=4, lr=1e-2, seed=0)
    history = bc.fit(demos)
    assert history.stopped_early
    assert len(history.val_loss) == history.best_epoch + 4 < 500


def test_minibatches_are_shuffled(monkeypatch):
    """Consecutive frames are near-copies: the first minibatch must not be frames 0..63."""
    seen = []
    step = bc_module.bc_step

    def spy(net, optimizer, obs, actions):
        seen.append(obs.copy())
        return step(net, optimizer, obs, actions)

    monkeypatch.setattr(bc_module, "bc_step", spy)
    demos = toy_demonstrations(200)
    bc = BehaviouralCloning(*spaces(), hidden=(8,), epochs=2, normalize_obs=False, seed=0)
    bc.fit(demos)
    first = demos.observations[:64].astype(np.float64)
    assert seen[0].shape == (64, 16) and not np.array_equal(seen[0], first)
    assert not np.array_equal(seen[0], seen[3])  # epoch 2 starts with another order
    rows = {tuple(r) for batch in seen[:3] for r in batch}  # epoch 1 covers the 160 training rows
    assert rows == {tuple(r) for r in demos.observations[:160].astype(np.float64)}


def test_same_seed_same_clone():
    demos = toy_demonstrations(200)
    a, b = (BehaviouralCloning(*spaces(), hidden=(8,), epochs=3, seed=4) for _ in range(2))
    a.fit(demos), b.fit(demos)
    np.testing.assert_array_equal(a.act_batch(demos.observations), b.act_batch(demos.observations))


def test_cloning_drives_the_track_it_was_shown():
    """3 laps of random1 recorded with noise injection (the expert's labels, noisy driving):
    the clone drives 2 laps of random1 without a crash, near the expert's 32 s a lap."""
    demos = record_demonstrations(laps=3, noise=0.2, seed=0)
    bc = BehaviouralCloning(*spaces(), hidden=(64, 64), epochs=100, seed=0)
    bc.fit(demos)
    result = race_metrics(bc, "random1", laps=2, max_lap_steps=1000)
    assert result.completed == 2
    assert result.crashes.sum() == 0
    assert np.all(result.lap_times < 40.0)


def test_bad_input():
    with pytest.raises(TypeError, match="action_space: expected a Box"):
        BehaviouralCloning(Box(0, 1, (16,)), Discrete(3))
    with pytest.raises(ValueError, match="val: expected"):
        BehaviouralCloning(*spaces(), val=1.0)
    with pytest.raises(ValueError, match="patience: expected"):
        BehaviouralCloning(*spaces(), patience=0)
    bc = BehaviouralCloning(*spaces(), hidden=(4,), epochs=1)
    wrong = Demonstrations(np.zeros((10, 4), np.float32), np.zeros((10, 2)))
    with pytest.raises(ValueError, match=r"demonstrations: expected observations of shape"):
        bc.fit(wrong)
    with pytest.raises(TypeError, match="demonstrations: expected a Demonstrations"):
        bc.fit((np.zeros((10, 16)), np.zeros((10, 2))))
    with pytest.raises(ValueError, match="demonstrations: expected enough pairs"):
        bc.fit(Demonstrations(np.zeros((1, 16), np.float32), np.zeros((1, 2))))
    with pytest.raises(ValueError, match=r"obs: expected an array of shape \(16,\)"):
        bc.act(np.zeros(4))
    with pytest.raises(ValueError, match=r"obs: expected an array of shape \(batch, 16\)"):
        bc.act_batch(np.zeros((3, 4)))
    with pytest.raises(ValueError, match="obs: expected finite values"):
        bc.act_batch(np.full((2, 16), np.nan))


def test_save_and_load(tmp_path):
    demos = toy_demonstrations(200)
    bc = BehaviouralCloning(*spaces(), hidden=(8, 4), activation="relu", epochs=3, seed=0)
    bc.fit(demos)
    bc.save(tmp_path / "bc.npz")
    back = BehaviouralCloning.load(tmp_path / "bc.npz")
    np.testing.assert_array_equal(
        back.act_batch(demos.observations), bc.act_batch(demos.observations)
    )
    with np.load(tmp_path / "bc.npz", allow_pickle=False) as data:
        assert all(data[k].dtype != object for k in data.files)
    Demonstrations(demos.observations, demos.actions).save(tmp_path / "demos.npz")
    with pytest.raises(ValueError, match="path: expected a file written by BehaviouralCloning"):
        BehaviouralCloning.load(tmp_path / "demos.npz")
    (tmp_path / "junk.npz").write_text("junk")
    with pytest.raises(ValueError, match="path: expected a file written by BehaviouralCloning"):
        BehaviouralCloning.load(tmp_path / "junk.npz")
