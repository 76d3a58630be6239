"""``REINFORCEConfig``: the hyper-parameters of :class:`tinyrl.agents.REINFORCE`, checked once.

The defaults are the talk's (200 hidden units, RMSprop, 20,000 moves per update, returns
restarted at every point and normalised) with Karpathy's gamma = 0.99; the learning rate
is ours (1e-3 instead of his 1e-4: one update per 20,000 moves is ~5x more moves per step
than his batch of 10 Atari games, so fewer, larger steps).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from tinyrl._checks import check_bool, check_choice, check_gamma, check_int, check_number, fail

__all__ = ["REINFORCEConfig"]


@dataclasses.dataclass(frozen=True)
class REINFORCEConfig:
    hidden: tuple = (200,)
    """Widths of the ReLU hidden layers (the talk: one layer of 200)."""
    gamma: float = 0.99
    """Discount of the return G_t."""
    restart: bool = True
    """Restart G at every nonzero reward (a point in Pong); False: episodic returns."""
    normalise: bool = True
    """Normalise G over each batch to mean 0, std 1."""
    baseline: bool = False
    """Subtract a running mean of past batches' returns from G (useful without normalise)."""
    batch_moves: int = 20_000
    """Moves (with known returns) per update; a point or episode must fit in it."""
    lr: float = 1e-3
    """Learning rate (at move 0, when it decays)."""
    lr_end: float | None = None
    """With ``lr_decay_moves``: the learning rate falls linearly from ``lr`` to ``lr_end``
    over that many moves, then stays; None: constant ``lr``."""
    lr_decay_moves: int | None = None
    """Moves over which the learning rate decays (set both or neither)."""
    optimizer: str = "rmsprop"
    """"rmsprop" (the talk's) or "adam"."""
    rho: float = 0.99
    """RMSprop's decay of the mean squared gradient."""
    chunk: int = 4096
    """Moves per forward/backward pass of an update (the gradients are summed): memory only."""
    sparse_input: bool = False
    """Act through a first layer that skips zero pixels (reinforce_sparse); measured slower
    than BLAS on this course's machine (benchmarks/bench_pong.py), so off by default."""
    dtype: type = np.float32
    """The network's dtype (float32: twice the speed; float64 for gradient checks)."""

    def __post_init__(self):
        hidden = self.hidden
        if not isinstance(hidden, (tuple, list)):
            fail("hidden", "a tuple of layer widths", hidden)
        object.__setattr__(self, "hidden", tuple(check_int("hidden", h, low=1) for h in hidden))
        check_gamma(self.gamma)
        check_bool("restart", self.restart)
        check_bool("normalise", self.normalise)
        check_bool("baseline", self.baseline)
        check_int("batch_moves", self.batch_moves, low=1)
        check_number("lr", self.lr, low=0, low_open=True)
        check_number("lr_end", self.lr_end, low=0, low_open=True, allow_none=True)
        check_int("lr_decay_moves", self.lr_decay_moves, low=1, allow_none=True)
        if (self.lr_end is None) != (self.lr_decay_moves is None):
            fail(
                "lr_decay_moves",
                f"set together with lr_end (lr_end={self.lr_end})",
                self.lr_decay_moves,
            )
        check_choice("optimizer", self.optimizer, ("rmsprop", "adam"))
        check_number("rho", self.rho, low=0, high=1, high_open=True)
        check_int("chunk", self.chunk, low=1)
        check_bool("sparse_input", self.sparse_input)
        if np.dtype(self.dtype) not in (np.float32, np.float64):
            fail("dtype", "np.float32 or np.float64", self.dtype)
