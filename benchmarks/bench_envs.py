"""Benchmark: tinyrl's CartPole against gymnasium's CartPole-v1, single and vectorised.

Run ``python benchmarks/bench_envs.py`` (``--quick`` for a shorter run). Not a test.

What is timed (best of ``--repeat`` runs, steps per second):

- single env: ``make("CartPole-v1")`` (tinyrl, TimeLimit included) against
  ``gymnasium.make("CartPole-v1")`` (TimeLimit, OrderEnforcing, PassiveEnvChecker), with
  uniformly random actions drawn beforehand (the same array for both), resetting at the end
  of each episode;
- 1024 envs: ``VectorCartPole(1024)`` against
  ``gymnasium.make_vec("CartPole-v1", num_envs=1024, vectorization_mode="vector_entry_point")``
  (gymnasium's ``CartPoleVectorEnv``), random actions drawn beforehand, autoreset inside;
  counted in env-steps per second (1024 per call).

Both sides run the same physics on the same actions (the tests check they agree bit for
bit), so the ratios compare only the cost of stepping. Timings on a shared machine are
noisy; the ratios measured within one run are what count.
"""

from __future__ import annotations

import tinyrl

tinyrl.use_single_threaded_blas()  # before NumPy loads its BLAS

import argparse
import time

import numpy as np

from tinyrl.envs import VectorCartPole, make


def single_env_rate(env, actions) -> float:
    """Steps per second of ``env`` over ``actions`` (reset when an episode ends)."""
    env.reset(seed=0)
    step, reset = env.step, env.reset
    start = time.perf_counter()
    for action in actions:
        _, _, terminated, truncated, _ = step(action)
        if terminated or truncated:
            reset()
    return len(actions) / (time.perf_counter() - start)


def vector_env_rate(envs, actions) -> float:
    """Env-steps per second of a vector env over ``actions`` of shape (calls, num_envs)."""
    envs.reset(seed=0)
    step = envs.step
    start = time.perf_counter()
    for batch in actions:
        step(batch)
    return actions.size / (time.perf_counter() - start)


def best(rate, make_env, actions, repeat) -> float:
    return max(rate(make_env(), actions) for _ in range(repeat))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=100_000, help="single-env steps per run")
    parser.add_argument("--vector-calls", type=int, default=2_000, help="vector step calls per run")
    parser.add_argument("--num-envs", type=int, default=1024)
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--quick", action="store_true", help="a tenth of the steps, 3 repeats")
    args = parser.parse_args(argv)
    if args.quick:
        args.steps, args.vector_calls, args.repeat = args.steps // 10, args.vector_calls // 10, 3
    import gymnasium

    rng = np.random.default_rng(0)
    single = [int(a) for a in rng.integers(2, size=args.steps)]  # Python ints for both
    batches = rng.integers(2, size=(args.vector_calls, args.num_envs))

    rows = []
    ours = best(single_env_rate, lambda: make("CartPole-v1"), single, args.repeat)
    theirs = best(single_env_rate, lambda: gymnasium.make("CartPole-v1"), single, args.repeat)
    rows.append(("CartPole-v1, 1 env, random actions", ours, theirs))
    ours = best(vector_env_rate, lambda: VectorCartPole(args.num_envs), batches, args.repeat)
    theirs = best(
        vector_env_rate,
        lambda: gymnasium.make_vec(
            "CartPole-v1", num_envs=args.num_envs, vectorization_mode="vector_entry_point"
        ),
        batches,
        args.repeat,
    )
    rows.append((f"CartPole, {args.num_envs} vectorised envs", ours, theirs))

    print(
        f"gymnasium {gymnasium.__version__}, numpy {np.__version__}; best of {args.repeat} runs "
        f"(noisy shared machine: compare the ratios)"
    )
    print(f"{'case':40s} {'tinyrl steps/s':>15s} {'gymnasium steps/s':>18s} {'ratio':>7s}")
    for name, ours, theirs in rows:
        print(f"{name:40s} {ours:15.3g} {theirs:18.3g} {ours / theirs:6.2f}x")


if __name__ == "__main__":
    main()
