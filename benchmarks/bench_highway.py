"""Benchmark: tinyrl's Highway (DeepTraffic) single and vectorised, against highway-env.

Run ``python benchmarks/bench_highway.py`` (``--quick`` for a shorter run). Not a test.
highway-env (``pip install ".[highway]"`` from the repository's root) is optional: without
it the last line is skipped.

What is timed (process CPU seconds, best of ``--repeat``), with uniformly random actions
drawn beforehand:

- ``Highway-v0`` (one road, ``make``, TimeLimit included, reset at each episode's end):
  simulated seconds per CPU second (a step is 0.5 simulated seconds) and env steps/s;
- ``VectorHighway(N)`` (N roads in one NumPy batch, the lecture's evaluation uses 10):
  simulated seconds per CPU second summed over the roads;
- highway-env's ``highway-fast-v0`` (``gymnasium.make``, its defaults: 1 policy step per
  simulated second, 5 simulation steps per policy step): env steps/s and simulated seconds
  per CPU second, and the ratios of tinyrl's to it.

The two simulators are not the same game (highway-env has 3 lanes of continuous IDM
traffic; DeepTraffic 7 lanes of cells), so the ratio compares the cost of one decision of
each, which is what a DQN's training time depends on. Timings on a shared machine are noisy;
the ratios measured within one run are what count. CPU time (``time.process_time``) is used
rather than wall-clock time because the machine is shared.
"""

from __future__ import annotations

import tinyrl

tinyrl.use_single_threaded_blas()  # before NumPy loads its BLAS

import argparse
import time

import numpy as np

from tinyrl.envs import VectorHighway, make
from tinyrl.envs.highway import DT


def single_rate(env, actions) -> float:
    """Steps per CPU second of ``env`` over ``actions`` (reset when an episode ends)."""
    env.reset(seed=0)
    start = time.process_time()
    for action in actions:
        _, _, terminated, truncated, _ = env.step(int(action))
        if terminated or truncated:
            env.reset()
    return len(actions) / (time.process_time() - start)


def vector_rate(envs, actions) -> float:
    """Road-steps per CPU second of a vector env over ``actions`` (calls, num_envs)."""
    envs.reset(seed=0)
    start = time.process_time()
    for batch in actions:
        envs.step(batch)
    return actions.size / (time.process_time() - start)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer steps")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--roads", type=int, default=10)
    args = parser.parse_args(argv)
    rng = np.random.default_rng(0)
    steps = 500 if args.quick else 3_000
    single = max(
        single_rate(make("Highway-v0"), rng.integers(0, 5, steps)) for _ in range(args.repeat)
    )
    calls = steps // 5
    vector = max(
        vector_rate(VectorHighway(args.roads), rng.integers(0, 5, (calls, args.roads)))
        for _ in range(args.repeat)
    )
    print(
        f"Highway-v0, one road:        {single:9,.0f} steps/s = {single * DT:9,.0f} simulated s/s"
    )
    print(
        f"VectorHighway({args.roads}) roads:  {vector:9,.0f} steps/s = "
        f"{vector * DT:9,.0f} simulated s/s ({vector / single:.1f}x one road)"
    )
    minutes = 10 * 30 * 60 / (vector * DT)
    print(f"the lecture's evaluation (10 runs x 30 min) in about {minutes:.1f} CPU seconds")
    try:
        import gymnasium
        import highway_env
    except ImportError:
        print('highway-env not installed (pip install ".[highway]" from a clone): no comparison')
        return
    gymnasium.register_envs(highway_env)
    env = gymnasium.make("highway-fast-v0")
    policy_hz = env.unwrapped.config["policy_frequency"]
    other_steps = 30 if args.quick else 200
    other = max(
        single_rate(env, rng.integers(0, 5, other_steps)) for _ in range(max(1, args.repeat - 1))
    )
    print(
        f"highway-fast-v0:            {other:9,.1f} steps/s = "
        f"{other / policy_hz:9,.1f} simulated s/s"
    )
    print(
        f"ratios, tinyrl / highway-fast-v0: {single / other:.0f}x env steps/s (one road), "
        f"{single * DT / (other / policy_hz):.0f}x simulated s/s (one road), "
        f"{vector * DT / (other / policy_hz):.0f}x simulated s/s ({args.roads} roads)"
    )


if __name__ == "__main__":
    main()
