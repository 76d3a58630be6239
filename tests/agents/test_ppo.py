"""The PPO agent: its gradient, seeding, both policies, the protocols, files and bad input."""

import numpy as np
import pytest

from tinyrl.agents import evaluate, train
from tinyrl.agents.ppo import PPO, PPOConfig, gaussian_log_prob
from tinyrl.agents.vector_training import make_vector_env, train_vector
from tinyrl.envs import make
from tinyrl.envs.spaces import Box, Discrete

OBS = Box(-1.0, 1.0, shape=(3,))
ACT = Box(-2.0, 2.0, shape=(2,))


def small(**kw):
    return dict(hidden=(8,), buffer_size=64, batch_size=16, epochs=2, **kw)


def test_the_thesis_preset_and_the_batch_size_check():
    c = PPOConfig.thesis()
    assert (c.batch_size, c.buffer_size, c.epsilon, c.beta, c.lam, c.gamma) == (
        1024, 10240, 0.2, 1e-3, 0.95, 0.99
    )  # fmt: skip
    assert (c.lr, c.lr_schedule, c.epochs, c.hidden, c.time_horizon, c.normalize_obs) == (
        3e-4, "linear", 3, (128, 128), 64, True
    )  # fmt: skip
    with pytest.raises(ValueError, match="batch_size: expected an int >= 1 that divides"):
        PPOConfig(buffer_size=1000, batch_size=64)
    with pytest.raises(ValueError, match="buffer_size: expected a multiple of the number"):
        agent = PPO(OBS, ACT, **small(), seed=0)
        agent.observe_batch(*transitions(np.random.default_rng(0), agent, 3))
    with pytest.raises(TypeError, match="unknown PPO hyper-parameter"):
        PPO(OBS, ACT, learning_rate=1.0)


def transitions(rng, agent, n):
    obs = rng.normal(size=(n, 3))
    actions = agent.act_batch(obs)
    return (
        obs,
        actions,
        rng.normal(size=n),
        rng.normal(size=(n, 3)),
        np.zeros(n, bool),
        np.zeros(n, bool),
    )


@pytest.mark.parametrize("discrete", [False, True])
def test_loss_gradient_matches_finite_differences_with_clipped_ratios(discrete):
    rng = np.random.default_rng(0)
    action_space = Discrete(3) if discrete else ACT
    agent = PPO(OBS, action_space, hidden=(5,), beta=0.1, seed=0)
    agent.theta += 0.3 * rng.normal(size=agent.theta.shape)  # away from the tiny output init
    b = 12
    obs = rng.normal(size=(b, 3))
    actions = rng.integers(0, 3, b) if discrete else rng.normal(size=(b, 2))
    A, R = rng.normal(size=(2, b))
    logp, _ = agent.log_prob_and_entropy(agent.policy.forward(obs), actions)
    old_logp = logp + rng.choice([-0.5, 0.0, 0.5], b)  # ratios e^0.5, 1, e^-0.5: some clipped
    loss, logs = agent.loss_gradient(obs, actions, A, R, old_logp)
    assert 0 < logs["clip_fraction"] < 1
    grad = agent.grad.copy()
    h = 1e-6
    for i in rng.choice(len(agent.theta), 40, replace=False):
        saved = agent.theta[i]
        agent.theta[i] = saved + h
        up, _ = agent.loss_gradient(obs, actions, A, R, old_logp)
        agent.theta[i] = saved - h
        down, _ = agent.loss_gradient(obs, actions, A, R, old_logp)
        agent.theta[i] = saved
        assert grad[i] == pytest.approx((up - down) / (2 * h), rel=1e-4, abs=1e-7)


def test_box_actions_are_clipped_and_scored_unclipped():
    agent = PPO(OBS, ACT, log_std_init=1.5, seed=0, **small())  # sigma 4.5: many clipped
    obs = np.zeros((64, 3))
    a = agent.act_batch(obs)
    assert a.dtype == np.float32 and np.all(np.abs(a) <= 2.0) and np.any(np.abs(a) == 2.0)
    raw = agent._last_raw
    assert np.any(np.abs(raw) > 2.0)
    agent.observe_batch(obs[:1], a[:1], np.zeros(1), obs[:1], np.array([False]), np.array([False]))
    assert agent.num_envs == 1  # the buffer keeps what pi drew, not what the env got
    agent2 = PPO(OBS, ACT, log_std_init=1.5, seed=0, **small())
    a2 = agent2.act_batch(obs[:1])
    agent2.observe_batch(obs[:1], a2, np.zeros(1), obs[:1], np.array([False]), np.array([False]))
    np.testing.assert_array_equal(agent2.rollout.actions[0, 0], agent2._last_raw[0])
    mu = agent.act_batch(obs, explore=False)
    np.testing.assert_array_equal(mu, np.clip(agent.policy.forward(obs), -2, 2).astype(np.float32))
    assert np.isfinite(gaussian_log_prob(raw, agent.policy.forward(obs), agent.log_std)).all()


def test_same_seed_same_run_bit_for_bit_and_another_seed_differs():
    def run(seed):
        envs = make_vector_env("CartPole-v1", 2)
        agent = PPO(envs.single_observation_space, envs.single_action_space, seed=seed, **small())
        history = train_vector(envs, agent, total_steps=400, seed=seed, verbose=0)
        return agent, history

    (a, h), (b, k), (c, _) = run(3), run(3), run(4)
    assert a.updates == 6
    np.testing.assert_array_equal(a.theta, b.theta)
    np.testing.assert_array_equal(h.returns, k.returns)
    assert h.metrics.keys() >= {"policy_loss", "value_loss", "entropy", "approx_kl"}
    assert not np.array_equal(a.theta, c.theta)


def test_gaussian_ppo_on_pendulum_bit_for_bit_through_gymnasium_async_and_sync():
    pytest.importorskip("gymnasium")

    def run(backend):
        envs = make_vector_env("Pendulum-v1", 2, backend=backend)
        agent = PPO(envs.single_observation_space, envs.single_action_space, seed=0, **small())
        train_vector(envs, agent, total_steps=256, seed=0, verbose=0)
        envs.close()
        return agent

    sync, async_ = run("sync"), run("async")
    assert sync.updates == 4 and sync.obs_rms.count == 256
    np.testing.assert_array_equal(sync.theta, async_.theta)  # processes change nothing


def test_ppo_learns_cartpole_and_works_under_the_single_env_train():
    envs = make_vector_env("CartPole-v1", 4)
    agent = PPO(envs.single_observation_space, envs.single_action_space, seed=0, buffer_size=1024)
    env = make("CartPole-v1")
    history = train_vector(envs, agent, total_steps=4096, seed=0, verbose=0)
    first, last = history.returns[:20].mean(), history.returns[-10:].mean()
    after = evaluate(env, agent, n_episodes=5, seed=100).mean
    assert first < 40 and last > first and after > 150, (first, last, after)
    single = PPO(env.observation_space, env.action_space, seed=0, **small())
    history = train(env, single, total_steps=300, seed=0, verbose=0)  # a batch of one
    assert single.updates == 4 and history.episodes > 0 and np.isnan(history.epsilon).all()
    assert isinstance(single.act(env.reset(seed=0)[0]), int)


def test_save_and_load_act_the_same(tmp_path):
    agent = PPO(OBS, ACT, seed=0, **small())
    rng = np.random.default_rng(1)
    for _ in range(64):
        agent.observe_batch(*transitions(rng, agent, 1))
    assert agent.updates == 1
    agent.save(tmp_path / "ppo.npz")
    loaded = PPO.load(tmp_path / "ppo.npz")
    obs = rng.normal(size=(5, 3))
    np.testing.assert_array_equal(
        loaded.act_batch(obs, explore=False), agent.act_batch(obs, explore=False)
    )
    assert loaded.steps == 64 and loaded.config == agent.config
    (tmp_path / "bad.npz").write_bytes(b"not a zip")
    with pytest.raises(ValueError, match="bad.npz"):
        PPO.load(tmp_path / "bad.npz")


def test_bad_input_names_the_argument():
    agent = PPO(OBS, ACT, seed=0, **small())
    obs = np.zeros(3)
    flags = (False, False)
    with pytest.raises(ValueError, match=r"action: expected an array of shape \(1, 2\)"):
        agent.observe(obs, np.zeros(3), 0.0, obs, *flags)
    with pytest.raises(ValueError, match="action: expected finite values, got nan"):
        agent.observe(obs, np.array([0.0, np.nan]), 0.0, obs, *flags)
    with pytest.raises(ValueError, match="obs: expected a batch of 1 observations"):
        agent.observe_batch(np.zeros((2, 3)), np.zeros((2, 2)), np.zeros(2), np.zeros((2, 3)),
                            np.zeros(2, bool), np.zeros(2, bool))  # fmt: skip
    with pytest.raises(ValueError, match="actions: expected an array of shape"):
        fresh = PPO(OBS, ACT, seed=0, **small())
        fresh.observe_batch(np.zeros((2, 3)), np.zeros((2, 1)), np.zeros(2), np.zeros((2, 3)),
                            np.zeros(2, bool), np.zeros(2, bool))  # fmt: skip
    with pytest.raises(ValueError, match="obs: expected an array of shape"):
        agent.act(np.zeros(4))
    with pytest.raises(ValueError, match="obs: expected finite values"):
        agent.act_batch(np.full((2, 3), np.inf))
    with pytest.raises(ValueError, match="reward: expected finite values"):
        agent.observe(obs, np.zeros(2), float("nan"), obs, *flags)
    with pytest.raises(TypeError, match="terminated: expected a bool array"):
        agent.observe(obs, np.zeros(2), 0.0, obs, 0, False)
    discrete = PPO(OBS, Discrete(2), seed=0, **small())
    with pytest.raises(ValueError, match=r"action: expected actions in \[0, 1\]"):
        discrete.observe(obs, 2, 0.0, obs, *flags)
    with pytest.raises(TypeError, match="PPO needs a Box action space"):
        PPO(OBS, Box(-1.0, 1.0, shape=(2, 2)))


def test_time_horizon_cuts_the_trace_where_it_ends_and_restarts_after_episode_ends():
    agent = PPO(OBS, ACT, seed=0, hidden=(4,), buffer_size=40, batch_size=40, time_horizon=4)
    rng = np.random.default_rng(0)
    for t in range(10):
        obs, a, r, nxt, term, trunc = transitions(rng, agent, 2)
        term[1] = t == 5  # copy 1's episode ends at step 5: its horizon restarts there
        agent.observe_batch(obs, a, r, nxt, term, trunc)
    ro = agent.rollout
    np.testing.assert_array_equal(np.flatnonzero(ro.truncated[:10, 0]), [3, 7])
    np.testing.assert_array_equal(np.flatnonzero(ro.truncated[:10, 1]), [3, 9])
    np.testing.assert_array_equal(np.flatnonzero(ro.terminated[:10, 1]), [5])


def test_act_errors_describe_the_users_observation_not_the_internal_batch():
    from tinyrl.envs import make
    from tinyrl.envs.spaces import Box, Discrete

    env = make("CartPole-v1")
    agent = PPO(env.observation_space, env.action_space, seed=0)
    with pytest.raises(
        ValueError, match=r"obs: expected an array of shape \(4,\), got shape \(3,\)"
    ):
        agent.act(np.zeros(3))
    with pytest.raises(ValueError, match=r"obs: expected an array of shape \(4,\), got shape \(\)"):
        agent.act("abc")
    with pytest.raises(ValueError, match=r"action_space.n: expected an int >= 2"):
        PPO(Box(-1, 1, shape=(2,)), Discrete(1))
