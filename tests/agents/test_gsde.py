"""gSDE (tinyrl.agents.gsde): the closed forms against a diagonal Gaussian and finite
differences, the noise's variance by sampling, and PPO's use of it (noise held for
``sde_sample_freq`` steps, redrawn after an update, the loss gradient, save and load)."""

import numpy as np
import pytest

from tinyrl.agents import PPO, PPOConfig
from tinyrl.agents.gsde import (
    sample_exploration_matrices,
    sde_entropy,
    sde_entropy_gradient,
    sde_log_prob,
    sde_log_prob_gradient,
    sde_noise,
    sde_variance,
)
from tinyrl.agents.ppo import gaussian_entropy, gaussian_log_prob
from tinyrl.envs.spaces import Box, Discrete

OBS, ACT = Box(-1.0, 1.0, shape=(3,)), Box(-2.0, 2.0, shape=(2,))


def _case(seed=0, B=7, F=5, A=2):
    rng = np.random.default_rng(seed)
    phi = rng.normal(size=(B, F))
    log_std = 0.3 * rng.normal(size=(F, A))
    mu, a = rng.normal(size=(2, B, A))
    return rng, phi, log_std, mu, a


def test_log_prob_and_entropy_are_a_diagonal_gaussians_with_sigma_of_the_state():
    _, phi, log_std, mu, a = _case()
    v = sde_variance(phi, log_std)
    np.testing.assert_allclose(v, [[(p**2 * np.exp(2 * log_std[:, j])).sum() for j in range(2)]
                                   for p in phi])  # fmt: skip
    per_state = [
        gaussian_log_prob(a[i : i + 1], mu[i : i + 1], 0.5 * np.log(v[i]))[0] for i in range(7)
    ]
    np.testing.assert_allclose(sde_log_prob(a, mu, phi, log_std), per_state)
    entropies = [gaussian_entropy(0.5 * np.log(v[i])) for i in range(7)]
    assert sde_entropy(phi, log_std) == pytest.approx(np.mean(entropies))


def test_gradients_match_finite_differences():
    rng, phi, log_std, mu, a = _case(1)
    w = rng.normal(size=len(a))
    dmu, dlog_std = sde_log_prob_gradient(a, mu, phi, log_std, w)
    h = 1e-6

    def weighted(m, s):
        return float(w @ sde_log_prob(a, m, phi, s))

    for idx in np.ndindex(mu.shape):
        step = np.zeros_like(mu)
        step[idx] = h
        fd = sde_log_prob(a, mu + step, phi, log_std) - sde_log_prob(a, mu - step, phi, log_std)
        assert dmu[idx] == pytest.approx(fd[idx[0]] / (2 * h), rel=1e-5, abs=1e-8)
    d_entropy = sde_entropy_gradient(phi, log_std)
    for idx in np.ndindex(log_std.shape):
        step = np.zeros_like(log_std)
        step[idx] = h
        fd = (weighted(mu, log_std + step) - weighted(mu, log_std - step)) / (2 * h)
        assert dlog_std[idx] == pytest.approx(fd, rel=1e-5, abs=1e-8)
        fd_h = (sde_entropy(phi, log_std + step) - sde_entropy(phi, log_std - step)) / (2 * h)
        assert d_entropy[idx] == pytest.approx(fd_h, rel=1e-5, abs=1e-8)


def test_the_noise_of_random_matrices_has_the_variance_v():
    rng, phi, log_std, _, _ = _case(2, B=3)
    E = sample_exploration_matrices(rng, log_std, 40_000)  # (n, F, A)
    noise = np.stack([sde_noise(np.repeat(p[None], len(E), 0), E) for p in phi])  # (B, n, A)
    np.testing.assert_allclose(noise.var(axis=1), sde_variance(phi, log_std), rtol=0.03)
    np.testing.assert_allclose(noise.mean(axis=1), 0.0, atol=0.05)


def _agent(**overrides):
    config = PPOConfig(hidden=(6,), sde_sample_freq=3, buffer_size=16, batch_size=8, epochs=1)
    return PPO(OBS, ACT, config=config, seed=0, **overrides)


def test_ppo_holds_each_copys_matrix_for_sde_sample_freq_steps():
    agent = _agent(normalize_obs=False)
    assert agent.log_std.shape == (6, 2)  # (features of the last hidden layer, act_dim)
    obs = np.random.default_rng(0).normal(size=(4, 3))
    mu = agent.act_batch(obs, explore=False)
    noises = [agent.act_batch(obs) - mu for _ in range(7)]  # clipping aside: mu is ~0
    for t in (1, 2, 4, 5):
        np.testing.assert_array_equal(noises[t], noises[t - 1])
    assert not np.allclose(noises[3], noises[2]) and not np.allclose(noises[6], noises[5])
    assert not np.allclose(noises[0][0], noises[0][1])  # one matrix per copy


def test_ppo_loss_gradient_matches_finite_differences_where_the_features_are_constant():
    # phi(s) is held constant in the variance (Stable-Baselines3's learn_features=False), so
    # the hidden layers' gradient is the mean's path only; the output layer, log_std and the
    # value network must match finite differences exactly.
    rng = np.random.default_rng(3)
    agent = _agent(beta=0.1)
    agent.theta += 0.3 * rng.normal(size=agent.theta.shape)
    b = 10
    obs, actions = rng.normal(size=(b, 3)), rng.normal(size=(b, 2))
    A, R = rng.normal(size=(2, b))
    logp, _ = agent.log_prob_and_entropy(agent.policy.forward(obs), actions)
    old_logp = logp + rng.choice([-0.5, 0.0, 0.5], b)
    agent.loss_gradient(obs, actions, A, R, old_logp)
    grad = agent.grad.copy()
    out_layer = [layer for layer in agent.policy.layers if hasattr(layer, "W")][-1]
    checked = [agent.log_std, out_layer.W, out_layer.b]
    checked += [layer.W for layer in agent.value.layers if hasattr(layer, "W")]
    h = 1e-6
    for array in checked:
        for idx in list(np.ndindex(array.shape))[:12]:
            i = np.flatnonzero(np.isin(agent.theta, array[idx]))  # its place in theta
            assert len(i) == 1
            i = i[0]
            saved = agent.theta[i]
            agent.theta[i] = saved + h
            up, _ = agent.loss_gradient(obs, actions, A, R, old_logp)
            agent.theta[i] = saved - h
            down, _ = agent.loss_gradient(obs, actions, A, R, old_logp)
            agent.theta[i] = saved
            assert grad[i] == pytest.approx((up - down) / (2 * h), rel=1e-4, abs=1e-7)


def test_ppo_with_gsde_is_deterministic_saves_and_redraws_after_an_update(tmp_path):
    rng = np.random.default_rng(4)
    runs = []
    for _ in range(2):
        agent, r = _agent(), np.random.default_rng(4)
        obs = r.normal(size=(2, 3))
        for _ in range(8):  # 16 steps of 2 copies: one update
            a = agent.act_batch(obs)
            nxt = r.normal(size=(2, 3))
            agent.observe_batch(obs, a, r.normal(size=2), nxt, np.zeros(2, bool), np.zeros(2, bool))
            obs = nxt
        runs.append(agent.theta.copy())
    np.testing.assert_array_equal(runs[0], runs[1])
    assert agent.updates == 1 and agent._sde_matrices is None  # the next rollout draws anew
    agent.save(tmp_path / "sde.npz")
    loaded = PPO.load(tmp_path / "sde.npz")
    assert loaded.config.sde_sample_freq == 3 and loaded.log_std.shape == (6, 2)
    obs = rng.normal(size=(5, 3))
    np.testing.assert_array_equal(
        loaded.act_batch(obs, explore=False), agent.act_batch(obs, explore=False)
    )


def test_bad_sde_settings_name_the_argument():
    with pytest.raises(ValueError, match="sde_sample_freq: expected an int >= 1"):
        PPOConfig(sde_sample_freq=0)
    with pytest.raises(ValueError, match="sde_sample_freq: expected None for Discrete"):
        PPO(OBS, Discrete(3), sde_sample_freq=4)
