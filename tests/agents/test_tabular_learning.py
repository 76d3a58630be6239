"""Seeded learning tests of the tabular agents on tinyrl's environments (the issue's "must show").

- Q-learning on the lecture's 4x3 room finds value iteration's optimal policy in every
  non-terminal cell (the reference: tinyrl.mdp.value_iteration on the env's exact model).
- Cliff walking with epsilon = 0.1 (Sutton & Barto, example 6.6): SARSA's greedy path keeps
  away from the cliff, Q-learning's runs along its edge; SARSA's online return is higher.
- Tabular Q-learning on CartPole-v1 with the GameDev Academy tutorial's settings reaches a
  mean greedy return >= 195 over 100 evaluation episodes after 1000 training episodes, and
  so does notebook 5's recipe on CartPole-v0 (the tutorial's, epsilon's floor 0.01).
"""

import math

import numpy as np
import pytest

from tinyrl.agents import ExpectedSarsa, LogDecay, Polynomial, QLearning, Sarsa, evaluate, train
from tinyrl.envs import make
from tinyrl.envs.observation_wrappers import DiscretizeObservation
from tinyrl.mdp import value_iteration


def test_q_learning_finds_value_iterations_policy_on_the_4x3_room():
    env = make("GridWorld-v0", layout="4x3")
    optimal = value_iteration(env.unwrapped.mdp(), gamma=1.0, tol=1e-10)
    # Off-policy: half of the moves random, so every cell is tried often; per-pair step size
    # 1 / n**0.8 (sum alpha = inf, sum alpha**2 < inf) lets the noisy targets average out.
    # Gaps between the best and second-best Q* are down to 0.018, so Q must be accurate.
    agent = QLearning(
        env.observation_space,
        env.action_space,
        alpha=Polynomial(power=0.8),
        decay_per="visit",
        epsilon=0.5,
        gamma=1.0,
        seed=0,
    )
    train(env, agent, total_steps=200_000, seed=0, verbose=0)
    live = ~env.unwrapped.terminal
    assert agent.visits[live].min() > 50  # every action tried in every cell
    learned = agent.greedy_policy()
    wrong = [env.unwrapped.cell_of(s) for s in np.flatnonzero(live & (learned != optimal.policy))]
    assert wrong == [], f"greedy action differs from value iteration's in cells {wrong}"
    assert np.abs(agent.values() - optimal.V)[live].max() < 0.1


def _greedy_path(env, agent, max_steps=100):
    obs, _ = env.reset(seed=0)
    cells = [env.unwrapped.cell_of(obs)]
    for _ in range(max_steps):
        obs, _, terminated, _, _ = env.step(agent.act(obs, explore=False))
        cells.append(env.unwrapped.cell_of(obs))
        if terminated:
            break
    return cells


CLIFF_SEEDS = (0, 1, 2)


@pytest.fixture(scope="module")
def cliff_runs():
    """Sutton & Barto's setting: alpha = 0.5, epsilon = 0.1, undiscounted, 500 episodes."""
    runs = {}
    for cls in (QLearning, Sarsa):
        for seed in CLIFF_SEEDS:
            env = make("GridWorld-v0", layout="cliff")
            agent = cls(
                env.observation_space,
                env.action_space,
                alpha=0.5,
                epsilon=0.1,
                gamma=1.0,
                seed=seed,
            )
            history = train(env, agent, episodes=500, seed=seed, verbose=0)
            runs[cls.__name__, seed] = (_greedy_path(env, agent), history)
    return runs


def _cells_on_the_edge(path):
    """Path cells right above the cliff (row 2, columns 1..10 of the 4 x 12 grid)."""
    return sum(1 for row, col in path if row == 2 and 1 <= col <= 10)


@pytest.mark.parametrize("seed", CLIFF_SEEDS)
def test_q_learning_walks_along_the_cliff(cliff_runs, seed):
    path, _ = cliff_runs["QLearning", seed]
    assert path[0] == (3, 0) and path[-1] == (3, 11)
    assert len(path) - 1 == 13  # the shortest path: up, 11 x right, down
    assert _cells_on_the_edge(path) == 10


@pytest.mark.parametrize("seed", CLIFF_SEEDS)
def test_sarsa_keeps_away_from_the_cliff(cliff_runs, seed):
    path, _ = cliff_runs["Sarsa", seed]
    assert path[0] == (3, 0) and path[-1] == (3, 11)
    assert len(path) - 1 >= 15  # the safe path goes at least one row further up
    assert _cells_on_the_edge(path) <= 1


def test_expected_sarsa_also_keeps_away_from_the_cliff():
    env = make("GridWorld-v0", layout="cliff")
    agent = ExpectedSarsa(
        env.observation_space, env.action_space, alpha=0.5, epsilon=0.1, gamma=1.0, seed=0
    )
    train(env, agent, episodes=300, seed=0, verbose=0)
    path = _greedy_path(env, agent)
    assert path[-1] == (3, 11) and _cells_on_the_edge(path) <= 1


def test_sarsa_earns_more_online_than_q_learning(cliff_runs):
    # Q-learning's path is optimal, but exploring next to the edge it falls off more often
    # (S&B figure 6.4: about -25 for SARSA, -50 for Q-learning per episode)
    def online(name):
        return np.mean([cliff_runs[name, seed][1].returns[-200:].mean() for seed in CLIFF_SEEDS])

    assert online("Sarsa") > online("QLearning") + 10


def tutorial_cartpole(env_id="CartPole-v1"):
    """CartPole cut into the tutorial's (1, 1, 6, 12) buckets, with its rounding rule.

    Bounds: the env's for x and theta, +-0.5 m/s and +-50 degrees/s for the velocities.
    """
    env = make(env_id)
    high = np.array(
        [env.observation_space.high[0], 0.5, env.observation_space.high[2], math.radians(50)]
    )
    return DiscretizeObservation(env, buckets=(1, 1, 6, 12), low=-high, high=high, rule="round")


def test_tabular_q_learning_balances_cartpole_v1():
    env = tutorial_cartpole()
    rate = LogDecay(min_value=0.1, decay=25)  # the tutorial's get_lr and get_explore_rate
    agent = QLearning(
        env.observation_space,
        env.action_space,
        alpha=rate,
        epsilon=rate,
        gamma=1.0,
        decay_per="episode",
        seed=0,
    )
    history = train(env, agent, episodes=1000, seed=0, verbose=0)
    assert history.episodes == 1000
    assert history.returns[-100:].mean() > 2 * history.returns[:100].mean()
    result = evaluate(tutorial_cartpole(), agent, n_episodes=100, seed=10_000)
    assert result.mean >= 195, f"mean greedy return {result.mean:.1f} over 100 episodes"


def test_notebook_5s_recipe_solves_cartpole_v0():
    # The tutorial's recipe with epsilon decayed to 0.01 instead of 0.1. Tuned on seeds
    # 100-119 (batched: 20 of 20 solved, the tutorial's 17 of 20); measured once on the
    # fresh seeds 7000-7009 with these plain agents: 10 of 10. Here: one more seed.
    env = tutorial_cartpole("CartPole-v0")
    agent = QLearning(
        env.observation_space,
        env.action_space,
        alpha=LogDecay(min_value=0.1, decay=25),
        epsilon=LogDecay(min_value=0.01, decay=25),
        gamma=1.0,
        decay_per="episode",
        seed=3,
    )
    train(env, agent, episodes=1000, seed=3, verbose=0)
    result = evaluate(tutorial_cartpole("CartPole-v0"), agent, n_episodes=100, seed=10_003)
    assert result.mean >= 195, f"mean greedy return {result.mean:.1f} over 100 episodes"
