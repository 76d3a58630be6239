"""KeepBest: the best checkpoint's weights come back, scores are taken once per interval."""

import doctest

import numpy as np
import pytest

from tinyrl.agents import DQN, PPO, checkpoints, make_vector_env, train, train_vector
from tinyrl.agents.checkpoints import KeepBest
from tinyrl.envs import make


def test_module_doctest():
    assert doctest.testmod(checkpoints).failed == 0


def _agent(env, seed=0):
    return DQN(env.observation_space, env.action_space, hidden=(16,), seed=seed, learning_starts=50)


def test_restore_gives_back_the_best_checkpoints_weights():
    env = make("CartPole-v1")
    agent = _agent(env)
    probe = np.random.default_rng(0).normal(size=(8, 4))
    outputs = {}

    def score(a):  # the score of checkpoint i is a fixed pattern; the 2nd is the best
        i = len(outputs)
        outputs[i] = a.q_values(probe).copy()
        return [1.0, 5.0, 2.0, 3.0, 0.0, 4.0][i % 6]

    keep = KeepBest(score, every=200, start=400)
    train(env, agent, total_steps=1_600, seed=0, verbose=0, callbacks=keep)
    assert keep.scores[0][0] >= 400
    assert keep.best_score == 5.0 and keep.best_steps == keep.scores[1][0]
    assert not np.allclose(agent.q_values(probe), outputs[1])  # it kept learning after
    keep.restore(agent)
    np.testing.assert_array_equal(agent.q_values(probe), outputs[1])


def test_one_score_per_interval_even_when_episodes_are_longer():
    env = make("CartPole-v1")
    agent = _agent(env)
    keep = KeepBest(lambda a: 0.0, every=3)  # CartPole episodes are longer than 3 steps
    history = train(env, agent, total_steps=300, seed=0, verbose=0, callbacks=keep)
    steps = [s for s, _ in keep.scores]
    assert steps == sorted(set(steps)) and len(steps) <= history.episodes
    assert keep.best_steps == steps[0]  # ties keep the first


def test_restore_without_a_checkpoint_leaves_the_agent_alone():
    env = make("CartPole-v1")
    agent = _agent(env)
    before = agent.q_values(np.zeros(4)).copy()
    keep = KeepBest(lambda a: 1.0, every=10_000)
    train(env, agent, total_steps=100, seed=0, verbose=0, callbacks=keep)
    assert keep.scores == [] and keep.best_score is None
    after = agent.q_values(np.zeros(4)).copy()
    keep.restore(agent)
    np.testing.assert_array_equal(agent.q_values(np.zeros(4)), after)
    assert before.shape == after.shape


def test_works_with_train_vector():
    class Batch:  # a minimal batch agent with a network attribute
        def __init__(self):
            self.inner = _agent(make("CartPole-v1"))
            self.q_network = self.inner.q_network

        def act_batch(self, obs, explore=True):
            return np.array([self.inner.act(o, explore) for o in obs])

        def observe_batch(self, obs, actions, rewards, next_obs, terminated, truncated):
            for row in zip(obs, actions, rewards, next_obs, terminated, truncated):
                self.inner.observe(*row)
            return {}

    envs = make_vector_env("CartPole-v1", 2)
    keep = KeepBest(lambda a: float(len(keep.scores)), every=100)  # later is better
    train_vector(envs, Batch(), total_steps=600, seed=0, verbose=0, callbacks=keep)
    assert len(keep.scores) >= 3 and keep.best_steps == keep.scores[-1][0]


def test_ppo_gets_back_its_weights_log_std_and_observation_statistics():
    envs = make_vector_env("Pendulum-v1", 2, backend="sync")
    agent = PPO(envs.single_observation_space, envs.single_action_space, seed=0,
                buffer_size=128, batch_size=32, epochs=2, sde_sample_freq=4)  # fmt: skip
    probe = np.random.default_rng(0).normal(size=(8, 3))
    seen = []

    def score(a):  # the second checkpoint is the best
        seen.append((a.act_batch(probe, explore=False), a.log_std.copy(), a.obs_rms.mean.copy()))
        return [1.0, 5.0, 2.0, 3.0][len(seen) % 4 - 1]

    keep = KeepBest(score, every=256, networks=("theta", "obs_rms"))
    train_vector(envs, agent, total_steps=2_400, seed=0, verbose=0, callbacks=keep)
    actions, log_std, obs_mean = seen[1]
    assert len(seen) >= 4 and not np.allclose(agent.obs_rms.mean, obs_mean)
    keep.restore(agent)
    np.testing.assert_array_equal(agent.act_batch(probe, explore=False), actions)
    np.testing.assert_array_equal(agent.log_std, log_std)  # a view into theta, still
    np.testing.assert_array_equal(agent.obs_rms.mean, obs_mean)
    assert np.shares_memory(agent.log_std, agent.theta)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(score=3.0, every=10), "score: expected a callable"),
        (dict(score=len, every=0), "every: expected"),
        (dict(score=len, every=10, start=-1), "start: expected"),
        (dict(score=len, every=10, networks="q_network"), "networks: expected"),
        (dict(score=len, every=10, networks=()), "networks: expected"),
        (dict(score=len, every=10, networks=("theta", 3)), "networks: expected"),
    ],
)
def test_bad_arguments_name_themselves(kwargs, match):
    with pytest.raises((TypeError, ValueError), match=match):
        KeepBest(**kwargs)


class _Event:  # what KeepBest reads from an EpisodeEnd
    def __init__(self, agent, total_steps):
        self.agent, self.total_steps = agent, total_steps


def test_any_attribute_comes_back_scalars_none_tuples_and_views_of_an_array():
    from types import SimpleNamespace

    base = np.arange(6.0)
    agent = SimpleNamespace(n=3, none=None, pair=(np.zeros(2), 1), view=base[2:4])
    keep = KeepBest(lambda a: 1.0, 1, networks=("n", "none", "pair", "view"))
    keep(_Event(agent, 1))
    agent.n, agent.none, agent.view[:] = 9, "changed", -1.0
    agent.pair[0][:] = 7.0  # the snapshot shares no array with the agent
    keep.restore(agent)
    assert agent.n == 3 and agent.none is None and agent.pair[1] == 1
    np.testing.assert_array_equal(agent.pair[0], [0.0, 0.0])
    np.testing.assert_array_equal(base, np.arange(6.0))  # written back through the view


def test_an_array_of_another_shape_is_refused_not_broadcast_into():
    from types import SimpleNamespace

    agent = SimpleNamespace(w=np.array([4.0]))
    keep = KeepBest(lambda a: 1.0, 1, networks=("w",))
    keep(_Event(agent, 1))
    agent.w = np.zeros(5)  # replaced, e.g. a bigger network's weights
    with pytest.raises(ValueError, match=r"w: expected an array of shape \(1,\)"):
        keep.restore(agent)
    np.testing.assert_array_equal(agent.w, np.zeros(5))  # not [4, 4, 4, 4, 4]
    agent.later = None  # e.g. PPO's gSDE matrices right after an update
    keep = KeepBest(lambda a: 1.0, 1, networks=("later",))
    keep(_Event(agent, 1))
    agent.later = np.ones(3)
    keep.restore(agent)
    assert agent.later is None  # not an array of NaN (None written into it in place)


def test_a_nan_score_is_recorded_but_does_not_block_later_checkpoints():
    from types import SimpleNamespace

    agent = SimpleNamespace(w=np.zeros(1))
    values = iter([float("nan"), 1.0, 3.0, float("nan"), 2.0])
    keep = KeepBest(lambda a: next(values), 1, networks=("w",))
    for t in range(1, 6):
        agent.w[:] = t
        keep(_Event(agent, t))
    assert len(keep.scores) == 5 and np.isnan(keep.scores[0][1])
    assert keep.best_score == 3.0 and keep.best_steps == 3
    keep.restore(agent)
    assert agent.w[0] == 3.0


def test_ppo_validation_is_inert_and_training_goes_on_after_restore(tmp_path):
    from tinyrl.agents import evaluate
    from tinyrl.agents.run_ppo import make_env

    envs = make_vector_env("Pendulum-v1", 2, backend="sync")
    agent = PPO(envs.single_observation_space, envs.single_action_space, seed=0,
                buffer_size=128, batch_size=32, epochs=2, sde_sample_freq=4)  # fmt: skip
    train_vector(envs, agent, total_steps=600, seed=0, verbose=0)  # mid-rollout, gSDE drawn
    before = (agent.rng.bit_generator.state, agent.batch_rng.bit_generator.state,
              agent.obs_rms.mean.copy(), agent._sde_matrices.copy(), agent._sde_age,
              agent.theta.copy(), agent.rollout.t)  # fmt: skip
    evaluate(make_env("Pendulum-v1"), agent, n_episodes=1, seed=3000)
    after = (agent.rng.bit_generator.state, agent.batch_rng.bit_generator.state,
             agent.obs_rms.mean, agent._sde_matrices, agent._sde_age, agent.theta,
             agent.rollout.t)  # fmt: skip
    for b, a in zip(before, after):  # greedy acting draws nothing and learns nothing
        assert np.array_equal(b, a) if isinstance(b, np.ndarray) else b == a
    keep = KeepBest(lambda a: -a.steps, 256, networks=("theta", "obs_rms"))  # the first is best
    train_vector(envs, agent, total_steps=1_200, seed=1, verbose=0, callbacks=keep)
    keep.restore(agent)
    probe = np.random.default_rng(0).normal(size=(5, 3))
    best = agent.act_batch(probe, explore=False)
    updates = agent.updates
    train_vector(envs, agent, total_steps=1_200, seed=2, verbose=0)  # Adam and gSDE go on
    assert agent.updates > updates and np.isfinite(agent.theta).all()
    assert np.shares_memory(agent.log_std, agent.theta)
    agent.save(tmp_path / "m.npz")
    loaded = PPO.load(tmp_path / "m.npz")
    keep.restore(loaded)  # into another agent of the same shape
    np.testing.assert_array_equal(loaded.act_batch(probe, explore=False), best)
