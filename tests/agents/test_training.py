"""train / evaluate: the shared loop, its History, seeding, callbacks, evaluation, errors."""

import doctest

import gymnasium as gym
import numpy as np
import pytest

from tinyrl.agents import (
    EpisodeEnd,
    Evaluation,
    History,
    QLearning,
    Sarsa,
    evaluate,
    history as history_module,
    train,
    training as training_module,
)


class Discrete:
    """A duck-typed Discrete space (n, shape (), sample, seed), not tinyrl's nor gymnasium's."""

    def __init__(self, n):
        self.n, self.shape, self._rng = n, (), np.random.default_rng()

    def seed(self, seed=None):
        self._rng = np.random.default_rng(seed)

    def sample(self):
        return int(self._rng.integers(self.n))


class Chain:
    """States 0..n-1 in a row, start at 0 or 1 (random); action 1 moves right, 0 left.

    Reaching n-1 terminates with reward +1, every other step gives 0; ``max_steps`` truncates.
    """

    def __init__(self, n=5, max_steps=50):
        self.observation_space, self.action_space = Discrete(n), Discrete(2)
        self.n, self.max_steps, self.rng = n, max_steps, np.random.default_rng()

    def reset(self, seed=None, options=None):
        if seed is not None:
            self.rng = np.random.default_rng(seed)
        self.s, self.t = int(self.rng.integers(2)), 0
        return self.s, {}

    def step(self, a):
        self.s = min(max(self.s + (1 if a == 1 else -1), 0), self.n - 1)
        self.t += 1
        terminated = self.s == self.n - 1
        return self.s, float(terminated), terminated, self.t >= self.max_steps, {}


class Scripted:
    """An agent that logs a scalar only from its second episode on, and counts calls."""

    epsilon = 0.5

    def __init__(self):
        self.episodes = 0
        self.calls = []

    def act(self, obs, explore=True):
        self.calls.append(("act", obs, explore))
        return 1

    def observe(self, obs, action, reward, next_obs, terminated, truncated):
        self.calls.append(("observe", obs, next_obs))
        logs = {"loss": 2.0} if self.episodes >= 1 else {}
        self.episodes += terminated or truncated
        return logs


def _agent(env, cls=QLearning, seed=0):
    return cls(
        env.observation_space, env.action_space, alpha=0.5, gamma=0.9, epsilon=0.3, seed=seed
    )


def test_history_records_every_episode_and_learns_the_chain():
    env = Chain()
    history = train(env, _agent(env), episodes=200, seed=0, verbose=0)
    assert isinstance(history, History)
    assert history.episodes == 200
    for field in (history.returns, history.lengths, history.epsilon, history.td_error):
        assert field.shape == (200,)
    assert history.total_steps == history.lengths.sum()
    assert np.all(history.epsilon == 0.3)
    assert history.wall_time > 0
    # the greedy path from state 1 to 4 is 3 steps; the last episodes are near it
    assert history.lengths[-50:].mean() < 6


def test_act_is_called_on_the_obs_just_observed():
    env = Chain()
    agent = Scripted()
    train(env, agent, episodes=3, seed=0, verbose=0)
    acts = [c for c in agent.calls if c[0] == "act"]
    observes = [c for c in agent.calls if c[0] == "observe"]
    assert all(explore for _, _, explore in acts)
    assert len(acts) == len(observes)
    for (_, obs, _), (_, prev_obs, _) in zip(acts, observes):
        assert obs == prev_obs


def test_metrics_first_reported_later_are_padded_with_nan():
    history = train(Chain(), Scripted(), episodes=3, seed=0, verbose=0)
    loss = history.metrics["loss"]
    assert np.isnan(loss[0]) and np.all(loss[1:] == 2.0)
    assert np.all(np.isnan(history.td_error))


def test_same_seed_same_run_bit_for_bit():
    runs = []
    for _ in range(2):
        env = Chain()
        agent = _agent(env, Sarsa)
        runs.append((train(env, agent, episodes=100, seed=3, verbose=0), agent.Q.copy()))
    (h1, q1), (h2, q2) = runs
    assert np.array_equal(h1.returns, h2.returns) and np.array_equal(h1.lengths, h2.lengths)
    assert np.array_equal(h1.td_error, h2.td_error) and np.array_equal(q1, q2)
    env = Chain()
    h3 = train(env, _agent(env, Sarsa), episodes=100, seed=4, verbose=0)
    assert not np.array_equal(h1.lengths, h3.lengths)


def test_seed_resets_once_then_none_and_seeds_the_action_space():
    env = Chain()
    seeds = []
    reset = env.reset
    env.reset = lambda seed=None, options=None: (seeds.append(seed), reset(seed))[1]
    train(env, _agent(env), episodes=4, seed=7, verbose=0)
    assert seeds == [7, None, None, None]
    draws = [env.action_space.sample() for _ in range(5)]
    env.action_space.seed(7)
    assert draws == [env.action_space.sample() for _ in range(5)]


def test_total_steps_stops_mid_episode_and_drops_the_unfinished_episode():
    env = Chain(max_steps=50)
    agent = Scripted()  # always moves right: from 0 or 1, episodes last 3 or 4 steps
    history = train(env, agent, total_steps=10, seed=0, verbose=0)
    assert history.total_steps == 10
    assert history.lengths.sum() <= 10 and history.lengths.sum() > 10 - 4
    both = train(Chain(), Scripted(), episodes=2, total_steps=1000, seed=0, verbose=0)
    assert both.episodes == 2


def test_callback_gets_episode_end_and_can_stop_training():
    events = []

    def stop_after_five(event):
        events.append(event)
        return event.episode == 4

    env = Chain()
    history = train(
        env,
        _agent(env),
        episodes=100,
        seed=0,
        verbose=0,
        callbacks=[stop_after_five, lambda e: None],
    )
    assert history.episodes == 5
    assert [e.episode for e in events] == list(range(5))
    last = events[-1]
    assert isinstance(last, EpisodeEnd) and last.history is history and last.env is env
    assert last.episode_return == history.returns[-1] and last.length == history.lengths[-1]
    assert last.total_steps == history.total_steps


def test_periodic_evaluation_on_a_separate_env():
    env, eval_env = Chain(), Chain()
    history = train(
        env,
        _agent(env),
        total_steps=600,
        seed=0,
        verbose=0,
        eval_env=eval_env,
        eval_every=200,
        eval_episodes=5,
    )
    assert history.eval_steps.tolist() == [200, 400, 600]
    assert history.eval_returns.shape == (3,) and history.eval_stds.shape == (3,)
    assert history.eval_returns[-1] == 1.0  # the greedy policy walks right to the goal


def test_evaluate_an_agent_or_a_callable():
    env = Chain(max_steps=20)
    result = evaluate(env, lambda obs: 1, n_episodes=7, seed=0)
    assert isinstance(result, Evaluation)
    assert result.returns.shape == (7,) and np.all(result.returns == 1.0)
    assert np.all((result.lengths == 3) | (result.lengths == 4))
    assert result.mean == 1.0 and result.std == 0.0
    stuck = evaluate(env, lambda obs: 0, n_episodes=2, seed=0)
    assert np.all(stuck.lengths == 20) and np.all(stuck.returns == 0.0)  # truncated
    capped = evaluate(env, lambda obs: 0, n_episodes=2, seed=0, max_steps=5)
    assert np.all(capped.lengths == 5)
    assert evaluate(env, Scripted(), n_episodes=2).mean == 1.0


def test_trains_on_a_plain_gymnasium_env_with_a_progress_bar(capsys):
    env = gym.make("FrozenLake-v1", is_slippery=False)
    agent = QLearning(
        env.observation_space, env.action_space, alpha=0.5, gamma=0.95, epsilon=0.2, seed=0
    )
    history = train(env, agent, episodes=300, seed=0, verbose=1)
    assert "return=" in capsys.readouterr().err
    assert evaluate(env, agent, n_episodes=5).mean == 1.0
    assert history.returns[-50:].mean() > 0.5


def test_verbose_0_writes_nothing(capsys):
    train(Chain(), Scripted(), episodes=5, seed=0, verbose=0)
    captured = capsys.readouterr()
    assert captured.err == "" and captured.out == ""


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({}, "episodes=... or total_steps"),
        ({"episodes": 0}, r"^episodes: expected an int >= 1 or None, got 0$"),
        ({"total_steps": 2.5}, r"^total_steps: expected an int >= 1 or None, got float 2.5$"),
        ({"episodes": 1, "eval_every": 10}, "eval_every needs eval_env"),
        ({"episodes": 1, "eval_episodes": 0}, r"^eval_episodes: expected an int >= 1, got 0$"),
        ({"episodes": 1, "verbose": 3}, r"^verbose: expected one of 0, 1, got 3$"),
        ({"episodes": 1, "seed": -1}, r"^seed: expected an int >= 0 or None, got -1$"),
        ({"episodes": 1, "seed": "0"}, r"^seed: expected an int >= 0 or None, got str '0'$"),
    ],
)
def test_bad_arguments(kwargs, match):
    env = Chain()
    with pytest.raises(ValueError, match=match):
        train(env, _agent(env), **kwargs)


@pytest.mark.parametrize("seed", [-1, 1.5, "0"], ids=repr)
def test_evaluate_checks_the_seed(seed):
    env = Chain()
    with pytest.raises(ValueError, match=r"^seed: expected an int >= 0 or None, got "):
        evaluate(env, _agent(env), n_episodes=1, seed=seed)


def test_not_an_agent():
    with pytest.raises(TypeError, match="lacks"):
        train(Chain(), object(), episodes=1)
    with pytest.raises(TypeError, match="^callbacks: expected callables, got int 1$"):
        train(Chain(), Scripted(), episodes=1, callbacks=[1])
    with pytest.raises(TypeError, match="policy must be an agent"):
        evaluate(Chain(), 3)


def test_docstring_examples():
    result = doctest.testmod(training_module)
    assert result.attempted > 0 and result.failed == 0


def test_evaluate_stops_a_policy_that_never_ends_the_episode():
    env = Chain(max_steps=10**9)
    result = evaluate(env, lambda obs: 0, n_episodes=2, seed=0)
    assert np.all(result.lengths == 10_000) and np.all(result.returns == 0.0)
    assert doctest.testmod(history_module).failed == 0


def test_same_run_through_gymnasiums_make_of_a_tinyrl_env():
    import tinyrl.gym  # registers tinyrl/<Name>-vN with gymnasium

    gym.register_envs(tinyrl.gym)
    from tinyrl.envs import make

    returns = []
    envs = make("GridWorld-v0", layout="cliff"), gym.make("tinyrl/GridWorld-v0", layout="cliff")
    for env in envs:
        agent = Sarsa(
            env.observation_space, env.action_space, alpha=0.5, epsilon=0.1, gamma=1.0, seed=0
        )
        returns.append(train(env, agent, episodes=30, seed=0, verbose=0).returns)
    assert np.array_equal(returns[0], returns[1])
