"""Benchmark: RaceTrack's ray casting and stepping, single and vectorised, against plain loops.

Run ``python benchmarks/bench_racetrack.py`` (``--quick`` for a shorter run). Not a test.

What is timed (best of ``--repeat`` runs):

1. **Ray casting alone** (readings of 16 rays per car on ``track2``, 170 wall and 16
   obstacle segments), in car-readings per second, for 1 and 64 cars at random poses on
   the road:
   - ``loop``: :func:`tinyrl.envs.raycast.cast_rays_loop`, the per-ray, per-segment Python
     loop a user would write first;
   - ``broadcast``: :func:`tinyrl.envs.raycast.cast_rays`, the same formula broadcast over
     cars x rays x segments (all segments);
   - ``cars``: ``RaceCars(fast=False).sense()``, what the env calls: the broadcast formula
     plus the readings split by kind (walls, obstacles);
   - ``grid``: ``RaceCars.sense()`` with the grid lookup (:mod:`tinyrl.envs.raycast_grid`):
     only the walls within reach of each car's cell (same readings, tested bit for bit).
   Ratios are to the loop.
2. **Stepping** (env-steps per second, resetting finished episodes), on the same
   pre-drawn actions (throttle U(0.3, 1), steering N(0, 0.3): crashes now and then):
   - ``make("RaceTrack-v0")`` alone and through gymnasium (``gymnasium.make("tinyrl/
     RaceTrack-v0")``, its wrappers included), if gymnasium is installed;
   - 16 cars: ``VectorRaceTrack(16)`` (one batch) with and without the grid, against
     tinyrl's ``SyncVectorEnv`` of 16 ``RaceTrack`` (one Python call per car).

Timings on a shared machine are noisy; the ratios measured within one run are what count.
"""

from __future__ import annotations

import tinyrl

tinyrl.use_single_threaded_blas()  # before NumPy loads its BLAS

import argparse
import time

import numpy as np

from tinyrl.envs import AutoresetMode, SyncVectorEnv, VectorRaceTrack, make
from tinyrl.envs.race_cars import RaceCars
from tinyrl.envs.raycast import cast_rays, cast_rays_loop
from tinyrl.envs.tracks import get_track


def random_poses(track, n, rng):
    """``n`` poses on the road: points of the centre line, shifted sideways, turned a little."""
    index = rng.integers(len(track.points), size=n)
    lateral = rng.uniform(-2.0, 2.0, n)
    poses = np.array([track.pose(i, s) for i, s in zip(index, lateral)])  # (n, 3)
    poses[:, 2] += rng.normal(0, 0.3, n)
    return poses


def cast_rate(n_cars, method, repeat, seconds, rng):
    """Car-readings per second of one ray-casting method for ``n_cars`` cars."""
    track = get_track("track2")
    ghosts = {"rays_see": ("walls", "obstacles"), "collide_with": ("walls", "obstacles")}
    cars = RaceCars([track], n_cars, fast=method == "grid", **ghosts)
    segments = np.vstack([track.walls, track.obstacle_segments])
    best = 0.0
    for _ in range(repeat):
        poses = random_poses(track, n_cars, rng)
        cars.x[:], cars.y[:], cars.heading[:] = poses.T
        origins, angles = poses[:, :2], poses[:, 2:3] - cars.ray_angles[None, :]  # (C, 16)
        calls, start = 0, time.perf_counter()
        while time.perf_counter() - start < seconds:
            if method == "loop":
                cast_rays_loop(origins, angles, segments, 20.0)
            elif method == "broadcast":
                cast_rays(origins, angles, segments, 20.0)
            else:  # "cars" (all segments) or "grid": RaceCars.sense(), readings per kind
                cars.sense()
            calls += 1
        best = max(best, calls * n_cars / (time.perf_counter() - start))
    return best


def step_rate(make_env, actions, repeat, vector):
    """Env-steps per second over ``actions`` (T, 2) or (T, N, 2), resetting finished copies."""
    best = 0.0
    for _ in range(repeat):
        env = make_env()
        env.reset(seed=0)
        start = time.perf_counter()
        for action in actions:
            out = env.step(action)
            if not vector and (out[2] or out[3]):
                env.reset()
        best = max(best, actions[..., 0].size / (time.perf_counter() - start))
    return best


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="shorter runs")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args(argv)
    seconds, steps = (0.3, 300) if args.quick else (1.0, 1500)
    rng = np.random.default_rng(0)

    print("1. Ray casting, 16 rays per car on track2 (car-readings per second)")
    for n_cars in (1, 64):
        methods = ("loop", "broadcast", "cars", "grid")
        rate = {m: cast_rate(n_cars, m, args.repeat, seconds, rng) for m in methods}
        others = (f"   {m} {rate[m]:8.0f} ({rate[m] / rate['loop']:5.1f}x)" for m in methods[1:])
        print(f"   {n_cars:3d} cars: loop {rate['loop']:8.0f}" + "".join(others))

    def actions(shape):
        a = np.empty(shape + (2,))
        a[..., 0] = rng.uniform(0.3, 1.0, shape)
        a[..., 1] = np.clip(rng.normal(0.0, 0.3, shape), -1, 1)
        return a

    print("2. Stepping (env-steps per second)")
    single = actions((steps,))
    tinyrl_rate = step_rate(lambda: make("RaceTrack-v0"), single, args.repeat, False)
    line = f"   1 car:   make('RaceTrack-v0') {tinyrl_rate:8.0f}"
    try:
        import gymnasium

        import tinyrl.gym

        gymnasium.register_envs(tinyrl.gym)
        gym_rate = step_rate(
            lambda: gymnasium.make("tinyrl/RaceTrack-v0"), single, args.repeat, False
        )
        line += f"   through gymnasium {gym_rate:8.0f} ({tinyrl_rate / gym_rate:4.2f}x)"
    except ImportError:
        line += "   (gymnasium not installed)"
    print(line)
    batch = actions((steps // 4, 16))
    ghosts = {"rays_see": ("walls", "obstacles"), "collide_with": ("walls", "obstacles")}
    grid = step_rate(lambda: VectorRaceTrack(16), batch, args.repeat, True)
    plain = step_rate(lambda: VectorRaceTrack(16, fast=False), batch, args.repeat, True)
    sync = step_rate(
        lambda: SyncVectorEnv(
            [lambda: make("RaceTrack-v0", **ghosts) for _ in range(16)],
            autoreset_mode=AutoresetMode.SAME_STEP,
        ),
        batch,
        args.repeat,
        True,
    )
    print(
        f"  16 cars:  VectorRaceTrack {grid:8.0f}   without the grid {plain:8.0f}"
        f" ({grid / plain:4.1f}x)   SyncVectorEnv of 16 RaceTracks {sync:8.0f}"
        f" ({grid / sync:4.1f}x)"
    )


if __name__ == "__main__":
    main()
