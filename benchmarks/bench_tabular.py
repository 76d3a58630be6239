"""Benchmark: agent-environment updates per second of tabular Q-learning.

Run ``python benchmarks/bench_tabular.py`` (``--quick`` for a shorter run). Not a test.

One "update" is one pass of the loop: ``act``, ``env.step``, ``observe`` (a Q-learning
update). What is timed (best of ``--repeat`` runs, ``train(..., verbose=0)`` with a fixed
step budget, epsilon = 0.1):

- ``GridWorld 4x3``: tinyrl's GridWorld (the lecture's room);
- ``CartPole, tinyrl``: tinyrl's CartPole-v1 under ``DiscretizeObservation`` with the
  tutorial's (1, 1, 6, 12) buckets;
- ``CartPole, gymnasium``: the same agent and the same wrapper around
  ``gymnasium.make("CartPole-v1")`` (TimeLimit, OrderEnforcing, PassiveEnvChecker), so the
  ratio against the row above is the cost of the environment;
- ``CartPole, gymnasium + its wrapper``: gymnasium's own ``DiscretizeObservation`` (same
  bucket rule), which is what a user picking gymnasium alone would write;
- ``hand-written loop``: the tutorial's loop written inline (no agent object, no ``train``)
  on the tinyrl env of the row it names, to show what the agent protocol and ``train`` cost.

Timings on a shared machine are noisy; the ratios measured within one run are what count.
"""

from __future__ import annotations

import tinyrl

tinyrl.use_single_threaded_blas()  # before NumPy loads its BLAS

import argparse
import math
import time

import numpy as np

from tinyrl.agents import QLearning, train
from tinyrl.envs import make
from tinyrl.envs.observation_wrappers import DiscretizeObservation

BUCKETS = (1, 1, 6, 12)


def tutorial_bounds(space):
    """The tutorial's bounds, widened by half a bucket (its rounding rule, see the tests)."""
    high = np.array([space.high[0], 0.5, space.high[2], math.radians(50)])
    b = np.array(BUCKETS)
    half = np.where(b > 1, high / np.maximum(b - 1, 1), 0.0)
    return -high - half, high + half


def discretised(env):
    """``env`` under tinyrl's DiscretizeObservation with the tutorial's buckets."""
    low, high = tutorial_bounds(env.observation_space)
    return DiscretizeObservation(env, buckets=BUCKETS, low=low, high=high)


def gym_discretised(env):
    """The same with gymnasium's wrappers only: it takes the bounds from the space, so the
    space is first replaced by the tutorial's bounded Box (its DiscretizeObservation clips)."""
    import gymnasium as gym

    low, high = tutorial_bounds(env.observation_space)
    bounded = gym.spaces.Box(low.astype(np.float32), high.astype(np.float32))
    env = gym.wrappers.TransformObservation(env, lambda obs: obs, bounded)
    return gym.wrappers.DiscretizeObservation(env, bins=BUCKETS)


def agent_rate(env, steps: int) -> float:
    """Updates per second of Q-learning driven by ``train``."""
    agent = QLearning(
        env.observation_space, env.action_space, alpha=0.1, gamma=0.99, epsilon=0.1, seed=0
    )
    history = train(env, agent, total_steps=steps, seed=0, verbose=0)
    return steps / history.wall_time


def hand_written_rate(env, steps: int) -> float:
    """Updates per second of the same algorithm written inline, as in the tutorial."""
    rng = np.random.default_rng(0)
    Q = np.zeros((env.observation_space.n, env.action_space.n))
    alpha, gamma, epsilon = 0.1, 0.99, 0.1
    s, _ = env.reset(seed=0)
    start = time.perf_counter()
    for _ in range(steps):
        a = int(rng.integers(Q.shape[1])) if rng.random() < epsilon else int(Q[s].argmax())
        s2, r, terminated, truncated, _ = env.step(a)
        Q[s, a] += alpha * (r + gamma * (not terminated) * Q[s2].max() - Q[s, a])
        s = s2
        if terminated or truncated:
            s, _ = env.reset()
    return steps / (time.perf_counter() - start)


def best_of(repeat: int, fn, *args) -> float:
    return max(fn(*args) for _ in range(repeat))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=100_000)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--quick", action="store_true", help="20 000 steps, 1 repeat")
    args = parser.parse_args(argv)
    steps, repeat = (20_000, 1) if args.quick else (args.steps, args.repeat)

    import gymnasium as gym

    rows = {
        "GridWorld 4x3, tinyrl": best_of(repeat, agent_rate, make("GridWorld-v0"), steps),
        "CartPole, tinyrl": best_of(repeat, agent_rate, discretised(make("CartPole-v1")), steps),
        "CartPole, gymnasium": best_of(
            repeat, agent_rate, discretised(gym.make("CartPole-v1")), steps
        ),
        "CartPole, gymnasium + its wrapper": best_of(
            repeat, agent_rate, gym_discretised(gym.make("CartPole-v1")), steps
        ),
        "hand-written loop, GridWorld 4x3": best_of(
            repeat, hand_written_rate, make("GridWorld-v0"), steps
        ),
        "hand-written loop, CartPole tinyrl": best_of(
            repeat, hand_written_rate, discretised(make("CartPole-v1")), steps
        ),
    }
    print(
        f"Q-learning updates per second ({steps} steps, best of {repeat}; noisy machine: "
        f"compare ratios)"
    )
    for name, rate in rows.items():
        print(f"  {name:38s} {rate:12,.0f}")
    ratio = rows["CartPole, tinyrl"] / rows["CartPole, gymnasium"]
    print(f"  ratio CartPole tinyrl / gymnasium (same agent and wrapper): {ratio:.2f}x")
    ratio = rows["CartPole, tinyrl"] / rows["CartPole, gymnasium + its wrapper"]
    print(f"  ratio CartPole tinyrl / gymnasium with its own wrapper:     {ratio:.2f}x")
    ratio = rows["GridWorld 4x3, tinyrl"] / rows["CartPole, tinyrl"]
    print(f"  ratio GridWorld / discretised CartPole (tinyrl):            {ratio:.2f}x")
    for env_name, key in (
        ("GridWorld 4x3", "GridWorld 4x3, tinyrl"),
        ("CartPole tinyrl", "CartPole, tinyrl"),
    ):
        ratio = rows[key] / rows[f"hand-written loop, {env_name}"]
        print(f"  ratio agent + train / hand-written loop, {env_name:16s} {ratio:.2f}x")


if __name__ == "__main__":
    main()
