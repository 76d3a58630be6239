"""Pong-v0 against Atari's ALE/Pong-v5, and the REINFORCE update against PyTorch.

    python benchmarks/bench_pong.py                 # both parts whose packages are installed
    PYTHONPATH=. /work/venv-bench/bin/python benchmarks/bench_pong.py --only update  # torch

1. **Simulator steps/s**, in one run: ``FrameDifference(Pong())`` one game at a time (80x80
   and 40x40), ``VectorPong(64, frame_difference=True)`` (64 games as one NumPy batch), and
   ``FrameDifference(AtariPongFrames(ALE/Pong-v5))``, the real game with the same
   preprocessing to 80x80 grey frames (needs ale-py; its step is 4 Atari frames, frameskip 4,
   the v5 default). Random moves; ratios to ALE.
2. **Acting moves/s**: pi(. | s) of one vector step's 64 frame differences through the
   1600-200-3 network: tinyrl dense (BLAS), tinyrl's sparse first layer, PyTorch.
3. **REINFORCE update moves/s**: one update (forward, loss gradient
   ``(pi - onehot(a)) G``, backward, RMSprop step) of the talk's 1600-200-3 network on
   ``--batch`` moves of real 40x40 frame differences: tinyrl dense (``sparse_input=False``),
   tinyrl with the sparse first layer (the default), and the same network, batch and
   optimiser in PyTorch (``torch.optim.RMSprop(alpha=0.99)``, float32, 1 thread).

Both contenders of each part run back to back in this process, so the ratios hold on a busy
machine even when the absolute numbers do not.
"""

import os

for _name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_name, "1")

import argparse
import time

import numpy as np

from tinyrl.agents import REINFORCE
from tinyrl.envs import Box, Discrete, FrameDifference, Pong, VectorPong


def steps_per_second(step, n_steps, moves_per_step=1):
    """Moves per second of ``step()`` called ``n_steps`` times (after a short warm-up)."""
    for _ in range(min(50, n_steps)):
        step()
    start = time.perf_counter()
    for _ in range(n_steps):
        step()
    return n_steps * moves_per_step / (time.perf_counter() - start)


def single_env_stepper(env, seed=0):
    rng = np.random.default_rng(seed)
    env.reset(seed=seed)

    def step():
        _, _, terminated, truncated, _ = env.step(int(rng.integers(3)))
        if terminated or truncated:
            env.reset()

    return step


def bench_envs(n_steps):
    results = {}
    for shape in ((80, 80), (40, 40)):
        env = FrameDifference(Pong(frame_shape=shape))
        results[f"Pong-v0 {shape[0]}x{shape[1]}, 1 game"] = steps_per_second(
            single_env_stepper(env), n_steps
        )
    for shape in ((80, 80), (40, 40)):
        envs = VectorPong(64, frame_shape=shape, frame_difference=True)
        envs.reset(seed=0)
        rng = np.random.default_rng(0)
        results[f"VectorPong {shape[0]}x{shape[1]}, 64 games"] = steps_per_second(
            lambda envs=envs: envs.step(rng.integers(3, size=64)), max(n_steps // 20, 50), 64
        )
    try:
        from tinyrl.envs.atari import make_atari_pong

        atari = FrameDifference(make_atari_pong())
        results["ALE/Pong-v5 + preprocessing 80x80"] = steps_per_second(
            single_env_stepper(atari), n_steps
        )
    except ImportError as error:
        print(f"ALE/Pong-v5 skipped: {error}")
    ale = results.get("ALE/Pong-v5 + preprocessing 80x80")
    print(f"\nsimulator steps/s ({n_steps} steps each, random moves)")
    for name, rate in results.items():
        ratio = f"{rate / ale:8.1f}x ALE" if ale else ""
        print(f"  {name:38s} {rate:12,.0f} {ratio}")
    return results


def frame_differences(n_moves, seed=0):
    """(n_moves, 1600) float32 frame differences and sampled-looking moves and returns."""
    envs = VectorPong(100, frame_shape=(40, 40), frame_difference=True)
    obs, _ = envs.reset(seed=seed)
    rng = np.random.default_rng(seed)
    rows = []
    while len(rows) * 100 < n_moves:
        obs, *_ = envs.step(rng.integers(3, size=100))
        rows.append(obs.reshape(100, -1))
    X = np.concatenate(rows)[:n_moves].astype(np.float32)
    return X, rng.integers(3, size=n_moves), rng.normal(size=n_moves).astype(np.float32)


def bench_act(n_calls):
    X = frame_differences(64)[0]
    print(f"\nacting: pi(. | s) of 64 frame differences, 1600-200-3 ({n_calls} calls)")
    results = {}
    for name, sparse in (("tinyrl dense", False), ("tinyrl sparse first layer", True)):
        agent = REINFORCE(Box(-1.0, 1.0, shape=(40, 40)), Discrete(3), sparse_input=sparse)
        obs = X.reshape(64, 40, 40)
        results[name] = steps_per_second(lambda a=agent: a.act_batch(obs), n_calls, 64)
    try:
        import torch

        torch.set_num_threads(1)
        net = torch.nn.Sequential(
            torch.nn.Linear(1600, 200), torch.nn.ReLU(), torch.nn.Linear(200, 3)
        )
        tX = torch.from_numpy(X)

        def torch_act():
            with torch.no_grad():
                torch.multinomial(torch.softmax(net(tX), dim=1), 1)

        results[f"PyTorch {torch.__version__}"] = steps_per_second(torch_act, n_calls, 64)
    except ImportError:
        print("PyTorch skipped: not installed (use /work/venv-bench)")
    _print_ratios(results)


def _print_ratios(results):
    torch_rate = next((v for k, v in results.items() if k.startswith("PyTorch")), None)
    for name, rate in results.items():
        ratio = f"{rate / torch_rate:8.2f}x PyTorch" if torch_rate else ""
        print(f"  {name:38s} {rate:12,.0f} moves/s {ratio}")


def bench_update(batch, repeats):
    X, actions, G = frame_differences(batch)
    print(f"\nREINFORCE update, 1600-200-3, {batch} moves of 40x40 frame differences "
          f"({np.count_nonzero(X) / X.shape[0]:.1f} nonzero pixels per move)")  # fmt: skip
    results = {}
    for name, sparse in (("tinyrl dense", False), ("tinyrl sparse first layer", True)):
        space = Box(-1.0, 1.0, shape=(40, 40))
        agent = REINFORCE(space, Discrete(3), sparse_input=sparse, chunk=batch, seed=0)

        def update(agent=agent):
            agent._batch, agent._batch_moves = [(X, actions, G)], batch
            agent.update()

        results[name] = steps_per_second(update, repeats, batch)
    try:
        import torch

        torch.set_num_threads(1)
        torch.manual_seed(0)
        net = torch.nn.Sequential(
            torch.nn.Linear(1600, 200), torch.nn.ReLU(), torch.nn.Linear(200, 3)
        )
        opt = torch.optim.RMSprop(net.parameters(), lr=3e-3, alpha=0.99, eps=1e-8)
        tX, ta, tG = torch.from_numpy(X), torch.from_numpy(actions), torch.from_numpy(G)

        def torch_update():
            G_norm = (tG - tG.mean()) / tG.std(unbiased=False)
            log_pi = torch.log_softmax(net(tX), dim=1)[torch.arange(batch), ta]
            loss = -(G_norm * log_pi).sum()
            opt.zero_grad()
            loss.backward()
            opt.step()

        results[f"PyTorch {torch.__version__}"] = steps_per_second(torch_update, repeats, batch)
    except ImportError:
        print("PyTorch skipped: not installed (use /work/venv-bench)")
    _print_ratios(results)
    return results


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", choices=("envs", "update"))
    parser.add_argument("--steps", type=int, default=3000, help="single-env steps per contender")
    parser.add_argument("--batch", type=int, default=5000, help="moves per update")
    parser.add_argument("--repeats", type=int, default=5, help="updates per contender")
    args = parser.parse_args()
    if args.only in (None, "envs"):
        bench_envs(args.steps)
    if args.only in (None, "update"):
        bench_act(200)
        bench_update(args.batch, args.repeats)
