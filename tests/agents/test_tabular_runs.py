"""tinyrl.agents.tabular_runs: N learners at once, held to the plain agents and to the book.

- The batched update is the plain one (``tinyrl.agents.tabular``) row by row, on the same
  transitions: bit for bit for Q-learning and SARSA, to rounding for Expected SARSA.
- Acting, GridCopies' steps and ``DiscretizeObservation.indices`` match what the single
  agent, the single env and the single wrapper do.
- Reference results, Sutton & Barto (2nd ed.) on the cliff at epsilon = 0.1: Figure 6.4
  (alpha = 0.5: SARSA about -25 per episode, Q-learning about -50) and Figure 6.3's trend
  (Expected SARSA does not suffer from alpha = 1, SARSA does).
"""

import math

import numpy as np
import pytest

from tinyrl.agents import EpsilonGreedy
from tinyrl.agents.tabular import expected_sarsa_update, q_learning_update, sarsa_update
from tinyrl.agents.tabular_runs import (
    GridCopies,
    TabularRuns,
    epsilon_greedy_runs,
    run_episodes,
    td_update_runs,
)
from tinyrl.envs import DiscretizeObservation, VectorCartPole, make


@pytest.mark.parametrize("method", ["q_learning", "sarsa", "expected_sarsa"])
def test_batched_update_is_the_plain_update_row_by_row(method):
    rng = np.random.default_rng(0)
    n, n_states, n_actions = 7, 5, 3
    Q = rng.normal(size=(n, n_states, n_actions))
    Q[:, 2] = Q[:, 2, :1]  # ties in state 2
    plain = Q.copy()
    for _ in range(50):
        s, s_next = rng.integers(n_states, size=n), rng.integers(n_states, size=n)
        a, a_next = rng.integers(n_actions, size=n), rng.integers(n_actions, size=n)
        r, terminated = rng.normal(size=n), rng.random(n) < 0.2
        alpha, eps = rng.random(n), rng.random(n)
        td_update_runs(Q, s, a, r, s_next, terminated, alpha, 0.9, method, a_next, eps)
        for i in range(n):
            args = (plain[i], s[i], a[i], r[i], s_next[i])
            if method == "q_learning":
                q_learning_update(*args, terminated[i], alpha[i], 0.9)
            elif method == "sarsa":
                sarsa_update(*args, a_next[i], terminated[i], alpha[i], 0.9)
            else:
                pi = EpsilonGreedy(eps[i]).probabilities(plain[i, s_next[i]])
                expected_sarsa_update(*args, pi, terminated[i], alpha[i], 0.9)
    if method == "expected_sarsa":
        np.testing.assert_allclose(Q, plain, rtol=1e-12, atol=1e-12)
    else:
        np.testing.assert_array_equal(Q, plain)


def test_zero_alpha_leaves_a_table_unchanged():
    Q = np.ones((2, 3, 2))
    td_update_runs(
        Q, [0, 0], [1, 1], [5.0, 5.0], [2, 2], [False, False], [0.0, 1.0], 1.0, "sarsa", [0, 0]
    )
    assert Q[0].tolist() == np.ones((3, 2)).tolist() and Q[1, 0, 1] == 6.0


def test_epsilon_greedy_runs_draws_epsilon_greedys_probabilities():
    q = np.array([[1.0, 3.0, 3.0, 0.0]] * 40_000)  # a tie between actions 1 and 2
    actions = epsilon_greedy_runs(q, 0.2, np.random.default_rng(0))
    frequencies = np.bincount(actions, minlength=4) / len(actions)
    expected = EpsilonGreedy(0.2).probabilities(q[0])  # 0.05, 0.45, 0.45, 0.05
    np.testing.assert_allclose(frequencies, expected, atol=0.01)
    assert (
        epsilon_greedy_runs(q[:, [0, 1, 3]], 0.0, np.random.default_rng(1)).tolist() == [1] * 40_000
    )


def test_grid_copies_step_as_the_gridworld_does():
    env = make("GridWorld-v0", layout="cliff")
    copies = GridCopies(env, 1)
    obs, _ = env.reset(seed=0)
    assert copies.reset(seed=0)[0].tolist() == [obs]
    for action in [0, 1, 1, 2, 1, 1, 1]:  # up, right, right, down (off the cliff), ...
        obs, reward, terminated, _, _ = env.step(action)
        s, r, term, _, _ = copies.step(np.array([action]))
        assert (s[0], r[0], term[0]) == (obs, reward, terminated)


def test_grid_copies_slip_as_often_as_the_room_says():
    env = make("GridWorld-v0", layout="4x3")  # 0.8 as intended, 0.1 each side
    copies = GridCopies(env, 30_000)
    copies.reset(seed=0)
    s, *_ = copies.step(np.zeros(30_000, dtype=np.int64))  # "up" from the start (2, 0)
    cells = [env.unwrapped.cell_of(i) for i in np.unique(s)]
    frequencies = np.bincount(s)[np.unique(s)] / len(s)
    assert dict(zip(cells, frequencies.round(2))) == {(1, 0): 0.8, (2, 0): 0.1, (2, 1): 0.1}


def test_discretize_indices_are_the_wrappers_observations():
    for rule in ("floor", "round"):
        env = DiscretizeObservation(
            make("CartPole-v1"),
            buckets=(1, 2, 6, 12),
            low=[-2.4, -0.5, -0.21, -math.radians(50)],
            high=[2.4, 0.5, 0.21, math.radians(50)],
            rule=rule,
        )
        obs = np.random.default_rng(0).normal(scale=[1, 0.5, 0.2, 1], size=(500, 4))
        assert env.indices(obs).tolist() == [env.observation(o) for o in obs]


def test_run_episodes_counts_every_cartpole_episode_once():
    runs = TabularRuns(3, 72, 2, alpha=0.1, epsilon=1.0, gamma=1.0, seed=0)
    env = DiscretizeObservation(
        make("CartPole-v1"), buckets=(1, 1, 6, 12), low=[-1, -1, -0.21, -1], high=[1, 1, 0.21, 1]
    )
    returns = run_episodes(
        runs, VectorCartPole(3, max_episode_steps=30), 20, seed=0, state_of=env.indices
    )
    assert returns.shape == (3, 20) and runs.episodes.tolist() == [20, 20, 20]
    assert returns.min() >= 8 and returns.max() <= 30  # a random policy: 8+ steps, 30 at most
    assert runs.Q.any()


def test_per_run_rate_tables_are_checked_and_looked_up():
    runs = TabularRuns(2, 1, 1, alpha=np.array([[0.5, 0.1], [1.0, 0.0]]), seed=0)
    assert runs.alpha(np.array([0, 5])).tolist() == [0.5, 0.0]
    with pytest.raises(ValueError, match=r"alpha: expected rates in \[0, 1\]"):
        TabularRuns(2, 1, 1, alpha=np.array([0.5, 2.0]))
    with pytest.raises(ValueError, match=r"epsilon: expected an ndarray of shape \(2,\)"):
        TabularRuns(2, 1, 1, epsilon=np.array([0.5, 0.1, 0.2]))
    with pytest.raises(ValueError, match="method: expected"):
        TabularRuns(2, 1, 1, method="dqn")


def _cliff(method, alpha, n_runs, episodes, seed):
    env = make("GridWorld-v0", layout="cliff")
    runs = TabularRuns(
        n_runs,
        env.observation_space.n,
        4,
        method=method,
        alpha=alpha,
        epsilon=0.1,
        gamma=1.0,
        seed=seed,
    )
    return run_episodes(runs, GridCopies(env, n_runs), episodes, seed=seed)


def test_figure_6_4_sarsa_about_minus_25_q_learning_about_minus_50():
    # 30 runs of 300 episodes; the mean of episodes 100-299 (the book's curves, 100 runs,
    # are flat from episode ~100 on: SARSA near -25, Q-learning near -50)
    sarsa = _cliff("sarsa", 0.5, 30, 300, seed=1)[:, 100:].mean()
    q_learning = _cliff("q_learning", 0.5, 30, 300, seed=2)[:, 100:].mean()
    assert -32 < sarsa < -19, sarsa
    assert -56 < q_learning < -44, q_learning


def test_figure_6_3_expected_sarsa_keeps_its_interim_performance_at_large_alpha():
    # interim performance: the mean return of the first 100 episodes (the book: 50,000 runs)
    alphas = np.array([0.5, 1.0])
    interim = {
        method: _cliff(method, np.repeat(alphas, 20), 40, 100, seed=3).reshape(2, -1).mean(axis=1)
        for method in ("sarsa", "expected_sarsa")
    }
    sarsa, expected = interim["sarsa"], interim["expected_sarsa"]
    assert expected[1] > -50, expected  # alpha = 1 is fine for Expected SARSA
    assert np.all(expected > sarsa + 10), (sarsa, expected)  # better than SARSA at both
