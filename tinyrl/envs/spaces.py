"""Action and observation spaces with Gymnasium's interface.

A space says which values an environment accepts or returns, and draws random members of
itself. Every space owns its random generator (``np_random``), seeded with ``seed(s)``
exactly like Gymnasium's (``numpy.random.default_rng(s)``), so ``Discrete(2).sample()``
after ``seed(s)`` gives the same numbers as ``gymnasium.spaces.Discrete(2)``.

tinyrl code only relies on the attributes below (``n``, ``start``, ``shape``, ``low``,
``high``, ``dtype``, ``sample``, ``contains``), so Gymnasium's own spaces work wherever
these do (duck typing).

>>> space = Discrete(3)
>>> space.seed(0)
[0]
>>> int(space.sample()) in (0, 1, 2), space.contains(2), space.contains(3)
(True, True, False)
>>> box = Box(low=-1.0, high=1.0, shape=(2,))
>>> box
Box(-1.0, 1.0, (2,), float32)
>>> box.contains(np.zeros(2, dtype=np.float32))
True
"""

from __future__ import annotations

import numpy as np

from tinyrl._checks import check_int, fail

__all__ = ["Space", "Discrete", "Box", "MultiDiscrete"]


class Space:
    """Base class: a set of values with ``shape``, ``dtype``, ``sample`` and ``contains``."""

    def __init__(self, shape=(), dtype=None, seed=None):
        self.shape = tuple(shape)
        self.dtype = None if dtype is None else np.dtype(dtype)
        self._np_random = None
        if seed is not None:
            self.seed(seed)

    @property
    def np_random(self) -> np.random.Generator:
        """The space's own generator; created unseeded on first use."""
        if self._np_random is None:
            self.seed(None)
        return self._np_random

    def seed(self, seed=None) -> list:
        """Seed the space's generator: ``np_random = numpy.random.default_rng(seed)``."""
        if seed is None:
            # Gymnasium draws a fresh seed so that it can be reported; so do we.
            seed = int(np.random.SeedSequence().entropy % 2**32)
        self._np_random = np.random.default_rng(seed)
        return [seed]

    def sample(self):
        raise NotImplementedError

    def contains(self, x) -> bool:
        raise NotImplementedError

    def __contains__(self, x) -> bool:
        return self.contains(x)


class Discrete(Space):
    """The integers ``start, start + 1, ..., start + n - 1`` (e.g. the actions of CartPole).

    Parameters
    ----------
    n : int
        Number of elements, ``n >= 1``.
    start : int, default 0
        The smallest element.
    seed : int, optional
        Seed of the space's generator.
    """

    def __init__(self, n: int, start: int = 0, seed=None):
        self.n = check_int("n", n, low=1)
        self.start = check_int("start", start)
        super().__init__((), np.int64, seed)

    def sample(self) -> np.int64:
        """A uniformly random element (the same draw as Gymnasium's ``Discrete.sample``)."""
        return self.start + self.np_random.integers(self.n, dtype=self.dtype)

    def contains(self, x) -> bool:
        """True for an integer (Python or NumPy scalar, or 0-d integer array) in range."""
        if isinstance(x, (np.generic, np.ndarray)):
            if x.shape != () or not np.issubdtype(x.dtype, np.integer):
                return False
        elif not isinstance(x, int):
            return False
        return self.start <= int(x) < self.start + self.n

    def __repr__(self) -> str:
        return (
            f"Discrete({self.n})" if self.start == 0 else f"Discrete({self.n}, start={self.start})"
        )

    def __eq__(self, other) -> bool:
        return isinstance(other, Discrete) and (self.n, self.start) == (other.n, other.start)


class Box(Space):
    """A box in R^shape: ``low <= x <= high`` element-wise (e.g. CartPole's observations).

    Parameters
    ----------
    low, high : float or ndarray
        Bounds, scalars or arrays; ``-inf`` / ``inf`` mark unbounded coordinates.
    shape : tuple of int, optional
        Needed when both bounds are scalars; otherwise taken from the arrays.
    dtype : numpy dtype, default float32
        The dtype of the members (Gymnasium's default).
    seed : int, optional
        Seed of the space's generator.

    Notes
    -----
    ``sample`` draws each coordinate uniformly on [low, high] when bounded on both sides,
    from a shifted exponential when bounded on one side and from a standard normal when
    unbounded (Gymnasium's rule).
    """

    def __init__(self, low, high, shape=None, dtype=np.float32, seed=None):
        dtype = np.dtype(dtype)
        if shape is None:
            shape = np.broadcast_shapes(np.shape(low), np.shape(high))
        shape = tuple(int(d) for d in shape)
        try:
            low64 = np.broadcast_to(np.asarray(low, dtype=np.float64), shape)
            high64 = np.broadcast_to(np.asarray(high, dtype=np.float64), shape)
        except ValueError:
            raise ValueError(
                f"low, high: expected bounds that broadcast to shape={shape}, got "
                f"shapes {np.shape(low)} and {np.shape(high)}"
            ) from None
        bounds = f"low={low!r}, high={high!r}"
        if np.isnan(low64).any() or np.isnan(high64).any():
            raise ValueError(f"low, high: expected bounds that are not NaN, got {bounds}")
        if dtype.kind in "iub" and not (np.isfinite(low64).all() and np.isfinite(high64).all()):
            raise ValueError(
                f"low, high: expected finite bounds for an integer dtype ({dtype}), got {bounds}"
            )
        self.low, self.high = low64.astype(dtype), high64.astype(dtype)
        if np.any(self.low > self.high):
            raise ValueError(f"low, high: expected low <= high element-wise, got {bounds}")
        super().__init__(shape, dtype, seed)

    def is_bounded(self) -> bool:
        """True if every coordinate has finite bounds on both sides."""
        return bool(np.all(np.isfinite(self.low)) and np.all(np.isfinite(self.high)))

    def sample(self) -> np.ndarray:
        """A random member of shape ``shape`` (see Notes)."""
        low, high = self.low.astype(np.float64), self.high.astype(np.float64)
        below, above = np.isfinite(low), np.isfinite(high)
        x = self.np_random.normal(size=self.shape)  # unbounded
        bounded = below & above
        x[bounded] = self.np_random.uniform(low[bounded], high[bounded])
        only_below = below & ~above
        x[only_below] = low[only_below] + self.np_random.exponential(size=only_below.sum())
        only_above = above & ~below
        x[only_above] = high[only_above] - self.np_random.exponential(size=only_above.sum())
        if self.dtype.kind in "iu":
            x = np.floor(x)
        return x.astype(self.dtype)

    def contains(self, x) -> bool:
        """True for an array of shape ``shape`` and a castable dtype inside the bounds."""
        if not isinstance(x, np.ndarray):
            try:
                x = np.asarray(x, dtype=self.dtype)
            except (ValueError, TypeError):
                return False
        return bool(
            x.shape == self.shape
            and np.can_cast(x.dtype, self.dtype)
            and np.all(x >= self.low)
            and np.all(x <= self.high)
        )

    def __repr__(self) -> str:
        def bound(a):
            return str(a.flat[0]) if a.size and np.all(a == a.flat[0]) else str(a)

        return f"Box({bound(self.low)}, {bound(self.high)}, {self.shape}, {self.dtype})"

    def __eq__(self, other) -> bool:
        return (
            isinstance(other, Box)
            and self.shape == other.shape
            and self.dtype == other.dtype
            and np.array_equal(self.low, other.low)
            and np.array_equal(self.high, other.high)
        )


class MultiDiscrete(Space):
    """A vector of independent Discrete choices, ``0 <= x[i] < nvec[i]``.

    The action space of a vector env with ``num_envs`` copies of a ``Discrete(n)`` env is
    ``MultiDiscrete([n] * num_envs)`` (Gymnasium's ``batch_space``).

    Parameters
    ----------
    nvec : sequence of int
        Number of choices of each coordinate, all >= 1.
    seed : int, optional
        Seed of the space's generator.
    """

    def __init__(self, nvec, seed=None):
        given = np.asarray(nvec)
        if given.ndim != 1 or given.size == 0 or given.dtype.kind not in "iu" or np.any(given < 1):
            fail("nvec", "a non-empty 1-d sequence of ints >= 1", nvec)
        self.nvec = given.astype(np.int64)
        super().__init__(self.nvec.shape, np.int64, seed)

    def sample(self) -> np.ndarray:
        """An int64 array of shape ``(len(nvec),)``."""
        return self.np_random.integers(self.nvec, dtype=self.dtype)

    def contains(self, x) -> bool:
        x = np.asarray(x)
        return bool(
            x.shape == self.shape
            and np.issubdtype(x.dtype, np.integer)
            and np.all(x >= 0)
            and np.all(x < self.nvec)
        )

    def __repr__(self) -> str:
        return f"MultiDiscrete({self.nvec.tolist()})"

    def __eq__(self, other) -> bool:
        return isinstance(other, MultiDiscrete) and np.array_equal(self.nvec, other.nvec)
