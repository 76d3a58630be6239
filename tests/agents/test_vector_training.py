"""train_vector: the loop of batch agents on SAME_STEP vector envs, row by row a real transition."""

import doctest

import numpy as np
import pytest

from tinyrl.agents import train, train_vector, vector_training as vector_training_module
from tinyrl.agents.vector_training import make_vector_env, transition_next_obs
from tinyrl.envs import AutoresetMode, CartPole, SyncVectorEnv, make


class Recorder:
    """A batch agent with a fixed, poor policy of obs alone (episodes end soon); records rows."""

    def __init__(self, log_every=None):
        self.rows = []  # (obs, action, reward, next_obs, terminated, truncated) per step
        self.acted_on = []
        self.log_every = log_every
        self.calls = 0

    @staticmethod
    def policy(obs):  # (n, 4) -> (n,)
        return (obs[..., 2] > 0.05).astype(np.int64)

    def act_batch(self, obs, explore=True):
        self.acted_on.append(np.array(obs))
        return self.policy(obs)

    def observe_batch(self, obs, actions, rewards, next_obs, terminated, truncated):
        self.rows.append(tuple(np.array(x) for x in (obs, actions, rewards, next_obs)))
        self.rows[-1] += (np.array(terminated), np.array(truncated))
        self.calls += 1
        if self.log_every and self.calls % self.log_every == 0:
            return {"loss": float(self.calls)}
        return {}

    # the single-env protocol, as a batch of one; no epsilon (a policy-gradient agent)
    def act(self, obs, explore=True):
        return int(self.policy(np.asarray(obs)[None])[0])

    def observe(self, obs, action, reward, next_obs, terminated, truncated):
        return {}


def _single_env_rows(seed, steps, max_episode_steps=None):
    env = make("CartPole-v1", max_episode_steps=max_episode_steps)
    obs, _ = env.reset(seed=seed)
    rows = []
    for _ in range(steps):
        action = int(Recorder.policy(obs[None])[0])
        next_obs, reward, terminated, truncated, _ = env.step(action)
        rows.append((obs, action, reward, next_obs, terminated, truncated))
        obs = env.reset()[0] if terminated or truncated else next_obs
    return rows


@pytest.mark.parametrize("max_episode_steps", [None, 7])
def test_each_copy_sees_the_transitions_of_a_single_env(max_episode_steps):
    envs = make_vector_env("CartPole-v1", 3, max_episode_steps=max_episode_steps)
    agent = Recorder()
    history = train_vector(envs, agent, total_steps=3 * 120, seed=5, verbose=0)
    assert history.total_steps == 360 and len(agent.rows) == 120
    for copy in range(3):
        expected = _single_env_rows(5 + copy, 120, max_episode_steps)
        for t, (got, want) in enumerate(zip(agent.rows, expected)):
            for field, (g, w) in enumerate(zip(got, want)):
                np.testing.assert_array_equal(g[copy], w, err_msg=f"copy {copy} t {t} #{field}")
    # the episodes History recorded are those the single envs played
    ended = sum(int((row[4] | row[5]).sum()) for row in agent.rows)
    assert history.episodes == ended > 3
    assert history.lengths.sum() <= 360 and np.all(np.isnan(history.epsilon))


def test_finished_rows_carry_the_last_observation_and_act_on_the_first():
    envs = make_vector_env("CartPole-v1", 2, max_episode_steps=4)
    agent = Recorder()
    train_vector(envs, agent, total_steps=2 * 9, seed=0, verbose=0)
    for t in (3, 7):  # truncated at the 4th and 8th step of each copy
        obs, _, _, next_obs, terminated, truncated = agent.rows[t]
        assert truncated.all() and not terminated.any()
        first = agent.acted_on[t + 1]  # what the agent acts on next: new episodes
        assert np.all(np.abs(first) <= 0.05) and not np.allclose(first, next_obs)
        np.testing.assert_array_equal(agent.rows[t + 1][0], first)


def test_gymnasium_backends_run_and_refuse_next_step():
    pytest.importorskip("gymnasium")
    import gymnasium

    for backend, env_id in (("sync", "CartPole-v1"), ("async", "tinyrl/CartPole-v1")):
        envs = make_vector_env(env_id, 2, backend=backend, max_episode_steps=20)
        try:
            history = train_vector(envs, Recorder(), total_steps=100, seed=0, verbose=0)
        finally:
            envs.close()
        assert history.episodes >= 4 and np.all(history.lengths <= 20)
    next_step = gymnasium.vector.SyncVectorEnv([lambda: gymnasium.make("CartPole-v1")])
    with pytest.raises(ValueError, match="autoreset_mode SAME_STEP.*got autoreset_mode 'NextStep'"):
        train_vector(next_step, Recorder(), total_steps=10)


def test_bad_arguments():
    envs = make_vector_env("CartPole-v1", 2)
    with pytest.raises(ValueError, match="got autoreset_mode 'NextStep'"):
        train_vector(SyncVectorEnv([CartPole]), Recorder(), total_steps=10)
    with pytest.raises(TypeError, match="^envs: expected a vector env"):
        train_vector(CartPole(), Recorder(), total_steps=10)
    with pytest.raises(TypeError, match=r"lacks \['act_batch', 'observe_batch'\]"):
        train_vector(envs, object(), total_steps=10)
    with pytest.raises(ValueError, match="^total_steps: expected an int >= 1"):
        train_vector(envs, Recorder(), total_steps=0)
    with pytest.raises(ValueError, match="^backend: expected one of"):
        make_vector_env("CartPole-v1", 2, backend="ray")
    with pytest.raises(ValueError, match=r"copies \[1\] ended, but info\['final_obs'\]"):
        transition_next_obs(np.zeros((2, 4)), np.array([False, True]), {})


def test_logs_callbacks_and_evaluation():
    envs = make_vector_env("CartPole-v1", 4)
    seen = []

    def stop_after_five(event):
        seen.append(event.episode)
        return event.episode >= 4

    agent = Recorder(log_every=10)
    history = train_vector(
        envs, agent, total_steps=100_000, seed=1, verbose=0, callbacks=stop_after_five,
        eval_env=make("CartPole-v1"), eval_every=200, eval_episodes=2,
    )  # fmt: skip
    assert seen == list(range(history.episodes)) and history.episodes >= 5
    assert history.total_steps < 100_000
    assert np.all(history.eval_steps % 200 < 4) and len(history.eval_steps) >= 1
    loss = history.metrics["loss"]  # the mean of what was logged between episode ends
    assert loss.shape == (history.episodes,) and np.all(np.isnan(loss) | (loss % 10 == 0))


def test_same_seed_same_run_and_single_env_train_without_epsilon():
    runs = [Recorder() for _ in range(2)]
    for agent in runs:
        train_vector(make_vector_env("CartPole-v1", 2), agent, total_steps=300, seed=3, verbose=0)
    for a, b in zip(runs[0].rows, runs[1].rows):
        for x, y in zip(a, b):
            np.testing.assert_array_equal(x, y)
    history = train(make("CartPole-v1"), Recorder(), episodes=3, seed=0, verbose=1)
    assert history.episodes == 3 and np.all(np.isnan(history.epsilon))


def test_native_next_step_env_is_named_in_the_error():
    from tinyrl.envs import VectorCartPole

    with pytest.raises(ValueError, match="make_vector_env builds one"):
        train_vector(VectorCartPole(2), Recorder(), total_steps=10)
    assert SyncVectorEnv([CartPole], autoreset_mode=AutoresetMode.SAME_STEP).num_envs == 1


def test_docstring_examples():
    result = doctest.testmod(vector_training_module)
    assert result.attempted > 0 and result.failed == 0


def test_a_gymnasium_backend_without_gymnasium_says_how_to_get_it(monkeypatch):
    import builtins

    real_import = builtins.__import__

    def no_gymnasium(name, *args, **kwargs):
        if name == "gymnasium":
            raise ImportError("No module named 'gymnasium'")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_gymnasium)
    with pytest.raises(ModuleNotFoundError, match=r'needs gymnasium \(pip install "\.\[gym\]"'):
        make_vector_env("CartPole-v1", 2, backend="async")
