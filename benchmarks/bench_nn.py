"""Benchmark: one training step of tinyrl.nn against PyTorch (CPU) and bare NumPy.

Run ``python benchmarks/bench_nn.py`` (add ``--quick`` for fewer repeats). Not a test.

What is timed (best of several repeats of many calls, in microseconds per call):

- one training step (forward, loss gradient, backward, SGD update) of a ReLU MLP with a
  linear output and the squared error, for 784-100-10 at batch 32 and 256 and 4-64-64-2
  (a DQN's Q-network) at batch 64; a batch-1 forward (a DQN choosing an action);
- the same step written by hand in NumPy, twice: plainly (fresh temporaries) and with
  preallocated gradient buffers (what tinyrl's layers do);
- PyTorch: ``zero_grad``, forward, ``mse`` loss, ``backward``, ``SGD.step``;
- tinyrl's batched backprop against a per-sample loop over the minibatch (the textbook
  style of Nielsen's ``network.py``) for the lecture's 784-30-10 sigmoid net at batch 10.

Fairness: everything runs single-threaded: ``torch.set_num_threads(1)`` and the BLAS
thread count of NumPy set to 1 (environment variables set before NumPy is imported).
All peers use the same dtype (float32 by default, ``--dtype float64`` for the other).
Timings on a shared machine are noisy; the ratios measured within one run are what count.
"""

from __future__ import annotations

import tinyrl

tinyrl.use_single_threaded_blas()  # before NumPy loads its BLAS

import argparse
import timeit

import numpy as np

from tinyrl.nn import MLP, losses, optim

LR = 1e-3


def best_time(func, repeats):
    """Best (least disturbed) time per call, in microseconds."""
    timer = timeit.Timer(func)
    number, _ = timer.autorange()
    return min(timer.repeat(repeats, number)) / number * 1e6


class HandWrittenMLP:
    """A ReLU MLP step written directly in NumPy, with nothing but the arithmetic."""

    def __init__(self, net: MLP, preallocate: bool):
        params = net.parameters()
        n = len(params) // 2
        self.W = [params[f"dense{i}.W"].copy() for i in range(n)]
        self.b = [params[f"dense{i}.b"].copy() for i in range(n)]
        self.dW = [np.empty_like(W) for W in self.W] if preallocate else None

    def forward(self, X):
        a = X
        for i, (W, b) in enumerate(zip(self.W, self.b)):
            z = a @ W + b
            a = np.maximum(z, 0) if i < len(self.W) - 1 else z
        return a

    def step(self, X, Y):
        acts = [X]
        for i, (W, b) in enumerate(zip(self.W, self.b)):
            z = acts[-1] @ W + b
            acts.append(np.maximum(z, 0) if i < len(self.W) - 1 else z)
        delta = (acts[-1] - Y) / len(X)  # squared error, batch mean
        for i in range(len(self.W) - 1, -1, -1):
            if self.dW is None:
                dW = acts[i].T @ delta
            else:
                dW = np.dot(acts[i].T, delta, out=self.dW[i])
            db = delta.sum(axis=0)
            if i > 0:
                delta = (delta @ self.W[i].T) * (acts[i] > 0)
            self.W[i] -= LR * dW
            self.b[i] -= LR * db


def torch_step_and_forward(torch, sizes, dtype):
    """A PyTorch model of the same shape, its training step and its no-grad forward."""
    modules = []
    for i, (n_in, n_out) in enumerate(zip(sizes, sizes[1:])):
        modules.append(torch.nn.Linear(n_in, n_out))
        if i < len(sizes) - 2:
            modules.append(torch.nn.ReLU())
    model = torch.nn.Sequential(*modules).to(dtype)
    opt = torch.optim.SGD(model.parameters(), lr=LR)
    mse = torch.nn.functional.mse_loss

    def step(X, Y):
        opt.zero_grad(set_to_none=True)
        loss = mse(model(X), Y, reduction="sum") / (2 * len(X))  # tinyrl's quadratic
        loss.backward()
        opt.step()

    def forward(X):
        with torch.no_grad():
            return model(X)

    return step, forward


def per_sample_step(net, X, Y, loss, optimizer):
    """The textbook minibatch step: backprop one sample at a time, sum the gradients."""
    sums = {name: np.zeros_like(g) for name, g in net.gradients().items()}
    for i in range(len(X)):
        out = net.forward(X[i : i + 1])  # (1, n_out)
        net.backward(loss.gradient(out, Y[i : i + 1]) / len(X), input_grad=False)
        for name, g in net.gradients().items():
            sums[name] += g
    optimizer.step(net.parameters(), sums)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dtype", choices=("float32", "float64"), default="float32")
    parser.add_argument("--quick", action="store_true", help="3 repeats instead of 7")
    args = parser.parse_args(argv)
    repeats = 3 if args.quick else 7
    dtype = np.dtype(args.dtype)
    try:
        import torch

        torch.set_num_threads(1)
        torch_dtype = getattr(torch, args.dtype)
    except ImportError:
        torch = None
    print(
        f"dtype {dtype}, single-threaded (torch {torch.__version__ if torch else 'absent'}, "
        f"numpy {np.__version__}); microseconds per call, best of {repeats}\n"
    )
    header = (
        f"{'case':<26}{'tinyrl':>9}{'numpy':>9}{'numpy+':>9}{'torch':>9}"
        f"{'torch/tinyrl':>14}{'tinyrl/numpy':>14}{'tinyrl/numpy+':>15}"
    )
    print(header)
    print("-" * len(header))
    rng = np.random.default_rng(0)
    cases = [
        ([784, 100, 10], 32, "step"),
        ([784, 100, 10], 256, "step"),
        ([4, 64, 64, 2], 64, "step"),
        ([4, 64, 64, 2], 1, "forward"),
        ([784, 100, 10], 1, "forward"),
    ]
    for sizes, batch, kind in cases:
        X = rng.normal(size=(batch, sizes[0])).astype(dtype)
        Y = rng.normal(size=(batch, sizes[-1])).astype(dtype)
        net = MLP(sizes, activation="relu", seed=0, dtype=dtype)
        plain, prealloc = HandWrittenMLP(net, False), HandWrittenMLP(net, True)
        sgd = optim.SGD(lr=LR)
        if kind == "step":
            times = [
                best_time(
                    lambda: net.train_step(X, Y, loss=losses.quadratic, optimizer=sgd), repeats
                ),
                best_time(lambda: plain.step(X, Y), repeats),
                best_time(lambda: prealloc.step(X, Y), repeats),
            ]
        else:
            times = [
                best_time(lambda: net.forward(X), repeats),
                best_time(lambda: plain.forward(X), repeats),
                float("nan"),
            ]
        if torch is not None:
            step, forward = torch_step_and_forward(torch, sizes, torch_dtype)
            Xt, Yt = torch.from_numpy(X), torch.from_numpy(Y)
            times.append(
                best_time(
                    (lambda: step(Xt, Yt)) if kind == "step" else (lambda: forward(Xt)), repeats
                )
            )
        else:
            times.append(float("nan"))
        t_tiny, t_np, t_np_pre, t_torch = times
        name = f"{'-'.join(map(str, sizes))} {kind} b{batch}"
        print(
            f"{name:<26}{t_tiny:>9.1f}{t_np:>9.1f}{t_np_pre:>9.1f}{t_torch:>9.1f}"
            f"{t_torch / t_tiny:>13.2f}x{t_tiny / t_np:>13.2f}x{t_tiny / t_np_pre:>14.2f}x"
        )

    # Batched backprop against the per-sample loop, the lecture's 784-30-10 sigmoid net.
    X = rng.random((10, 784)).astype(dtype)
    Y = np.eye(10, dtype=dtype)[rng.integers(0, 10, 10)]
    net = MLP([784, 30, 10], activation="sigmoid", output_activation="sigmoid", seed=0, dtype=dtype)
    sgd = optim.SGD(lr=3.0)
    t_batch = best_time(lambda: net.train_step(X, Y, loss=losses.quadratic, optimizer=sgd), repeats)
    t_loop = best_time(lambda: per_sample_step(net, X, Y, losses.quadratic, sgd), repeats)
    print(
        f"\n784-30-10 sigmoid step b10: batched {t_batch:.1f} us, per-sample loop "
        f"{t_loop:.1f} us: batched is {t_loop / t_batch:.2f}x faster"
    )
    print(
        "\nnumpy = hand-written step with fresh temporaries; numpy+ = with preallocated "
        "weight gradients.\nTargets: torch/tinyrl >= 1 at 784-100-10 b256, >= 3 at "
        "4-64-64-2 and batch-1 forward; tinyrl/numpy <= 1.3; batched >= 4x the loop."
    )


if __name__ == "__main__":
    main()
