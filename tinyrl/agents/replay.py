"""Experience replay: a fixed-size memory of transitions, sampled uniformly at random.

The lecture's deep Q-learning algorithm starts with "initialise the replay memory", stores
every transition ``(s, a, r, s', terminated)`` in it, and trains on random mini-batches drawn
from it, so that consecutive, strongly correlated steps of one episode do not all land in the
same gradient step (``seeds/000``, "Deep Q-Learning Algorithm"; ``seeds/002``, "Experience
Replay").

The memory is a *ring buffer*: one preallocated array per field, a write position that wraps
around, so adding a transition is O(1) and, once full, overwrites the oldest one.

>>> import numpy as np
>>> buf = ReplayBuffer(3, obs_shape=(2,), seed=0)
>>> for t in range(4):                  # the 4th transition overwrites the 1st
...     buf.add([t, t], action=t % 2, reward=1.0, next_obs=[t + 1, t + 1], terminated=False)
>>> len(buf), buf.capacity
(3, 3)
>>> sorted(buf.obs[:, 0].tolist())      # the first obs, 0, was overwritten by 3
[1.0, 2.0, 3.0]
>>> batch = buf.sample(5)
>>> batch.obs.shape, batch.actions.shape, batch.terminated.dtype
((5, 2), (5,), dtype('bool'))
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

import numpy as np

from tinyrl._checks import (
    ArgumentTypeError,
    check_bool,
    check_index,
    check_int,
    check_observation,
    check_reward,
    fail,
)


@dataclass
class Batch:
    """A mini-batch of transitions; every field has ``batch_size`` rows.

    Attributes
    ----------
    obs : ndarray of shape ``(batch_size, *obs_shape)``
        States ``s``.
    actions : ndarray of shape (batch_size,), int64
        Actions ``a`` taken in ``s``.
    rewards : ndarray of shape (batch_size,)
        Rewards ``r`` received for taking ``a``.
    next_obs : ndarray of shape ``(batch_size, *obs_shape)``
        States ``s'`` reached.
    terminated : ndarray of shape (batch_size,), bool
        ``s'`` is terminal: its value is 0 and the TD target must not bootstrap from it.
    truncated : ndarray of shape (batch_size,), bool
        The episode was cut by a time limit at ``s'``: ``s'`` is *not* terminal, so the
        target still bootstraps from it. Kept apart from ``terminated`` on purpose.
    """

    obs: np.ndarray
    actions: np.ndarray
    rewards: np.ndarray
    next_obs: np.ndarray
    terminated: np.ndarray
    truncated: np.ndarray

    def __len__(self) -> int:
        return len(self.actions)


def _physical_memory() -> int | None:
    """The machine's memory in bytes, or None where the OS does not say (Windows)."""
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (AttributeError, OSError, ValueError):
        return None


def _fits(memory: int | None, row: int) -> str:
    """What the message of a capacity too large for the memory says it expected."""
    if memory is None:
        return f"an int whose storage ({row} bytes per transition) can be allocated"
    return (
        f"an int <= {memory // row} (transitions of {row} bytes that fit in this machine's "
        f"{memory / 2**30:.1f} GiB)"
    )


class ReplayBuffer:
    """A ring buffer of the last ``capacity`` transitions, with seeded uniform sampling.

    Parameters
    ----------
    capacity : int
        Maximum number of transitions kept; older ones are overwritten. The storage of all
        of them is allocated at once, so it must fit in the machine's memory.
    obs_shape : tuple of int
        Shape of one observation, e.g. ``(4,)`` for CartPole (``observation_space.shape``).
    dtype : numpy dtype, default float32
        Storage type of observations and rewards (float32 halves the memory and matches
        the Q-network's dtype when it is float32).
    seed : int, optional
        Seed of the buffer's own generator for :meth:`sample`.
    rng : numpy.random.Generator, optional
        Use this generator instead of making one from ``seed``.
    n_actions : int, optional
        With it, :meth:`add` refuses an action outside 0 .. n_actions - 1.

    Attributes
    ----------
    obs, next_obs : ndarray of shape ``(capacity, *obs_shape)``
    actions : ndarray of shape (capacity,), int64
    rewards : ndarray of shape (capacity,)
    terminated, truncated : ndarray of shape (capacity,), bool
        The storage itself; only the first ``len(buffer)`` rows are filled (in write
        order until the buffer wraps around).
    """

    def __init__(
        self, capacity, obs_shape, *, dtype=np.float32, seed=None, rng=None, n_actions=None
    ):
        capacity = check_int("capacity", capacity, low=1)
        try:
            dims = np.atleast_1d(obs_shape).tolist() if np.ndim(obs_shape) <= 1 else None
        except (TypeError, ValueError):
            dims = None
        if dims is None or not all(type(n) is int and n >= 1 for n in dims):
            fail("obs_shape", "a tuple of ints >= 1", obs_shape)
        obs_shape = tuple(dims)
        if rng is not None and not isinstance(rng, np.random.Generator):
            fail("rng", "a numpy.random.Generator or None", rng, error=ArgumentTypeError)
        self.n_actions = check_int("n_actions", n_actions, low=1, allow_none=True)
        self.capacity = int(capacity)
        self.obs_shape = obs_shape
        self.dtype = np.dtype(dtype)
        seed = check_int("seed", seed, low=0, allow_none=True)
        self.rng = rng if rng is not None else np.random.default_rng(seed)
        row = (2 * math.prod(obs_shape) + 1) * self.dtype.itemsize + 8 + 2  # bytes per transition
        memory = _physical_memory()
        if memory is not None and self.capacity * row > memory:
            fail("capacity", _fits(memory, row), capacity)
        try:
            self.obs = np.zeros((self.capacity, *obs_shape), dtype=self.dtype)
            self.next_obs = np.zeros_like(self.obs)
            self.actions = np.zeros(self.capacity, dtype=np.int64)
            self.rewards = np.zeros(self.capacity, dtype=self.dtype)
            self.terminated = np.zeros(self.capacity, dtype=bool)
            self.truncated = np.zeros(self.capacity, dtype=bool)
        except MemoryError:
            fail("capacity", _fits(memory, row), capacity)
        self._pos = 0  # the row the next transition is written to
        self._size = 0  # rows filled so far, at most capacity

    def __len__(self) -> int:
        return self._size

    @property
    def nbytes(self) -> int:
        """Memory held by the storage arrays, in bytes (the whole capacity, filled or not)."""
        fields = (
            self.obs,
            self.next_obs,
            self.actions,
            self.rewards,
            self.terminated,
            self.truncated,
        )
        return sum(a.nbytes for a in fields)

    def __repr__(self) -> str:
        return (
            f"ReplayBuffer(capacity={self.capacity}, obs_shape={self.obs_shape}, "
            f"len={self._size}, nbytes={self.nbytes})"
        )

    def add(self, obs, action, reward, next_obs, terminated, truncated=False) -> None:
        """Store one transition ``(s, a, r, s', terminated, truncated)``; O(1).

        Parameters
        ----------
        obs, next_obs : array_like of shape obs_shape
            Finite numbers (one NaN would turn a network trained on them into NaN).
        action : int
            An int or integral NumPy scalar, >= 0 (< n_actions if given): no float is
            truncated and no negative index wraps around.
        reward : float
            A finite number (not a bool).
        terminated, truncated : bool
            ``bool``, ``numpy.bool_`` or a 0-d bool array; anything else (``"False"``, 0) is
            refused, not read as true or false.
        """
        obs = check_observation("obs", obs, self.obs_shape)
        next_obs = check_observation("next_obs", next_obs, self.obs_shape)
        action = check_index("action", action, self.n_actions)
        reward = check_reward(reward)
        terminated = check_bool("terminated", terminated)
        truncated = check_bool("truncated", truncated)
        i = self._pos
        self.obs[i] = obs
        self.actions[i] = action
        self.rewards[i] = reward
        self.next_obs[i] = next_obs
        self.terminated[i] = terminated
        self.truncated[i] = truncated
        self._pos = (i + 1) % self.capacity
        self._size = min(self._size + 1, self.capacity)

    def empty_batch(self, batch_size) -> Batch:
        """Preallocated arrays for ``batch_size`` transitions, to pass to ``sample(out=...)``."""
        return Batch(
            obs=np.empty((batch_size, *self.obs_shape), dtype=self.dtype),
            actions=np.empty(batch_size, dtype=np.int64),
            rewards=np.empty(batch_size, dtype=self.dtype),
            next_obs=np.empty((batch_size, *self.obs_shape), dtype=self.dtype),
            terminated=np.empty(batch_size, dtype=bool),
            truncated=np.empty(batch_size, dtype=bool),
        )

    def sample(self, batch_size, *, out: Batch | None = None) -> Batch:
        """Draw ``batch_size`` stored transitions uniformly at random, with replacement.

        Parameters
        ----------
        batch_size : int
        out : Batch, optional
            Arrays from :meth:`empty_batch` to fill in place instead of allocating new ones
            (a training loop samples thousands of batches; reusing memory keeps it fast).

        Returns
        -------
        Batch
            Copies of the sampled rows (``out`` itself when given).
        """
        if self._size == 0:
            raise ValueError("cannot sample from an empty ReplayBuffer: add transitions first")
        batch_size = check_int("batch_size", batch_size, low=1)
        if out is None:
            out = self.empty_batch(batch_size)
        elif len(out) != batch_size:
            raise ValueError(f"out holds {len(out)} transitions, expected batch_size={batch_size}")
        idx = self.rng.integers(0, self._size, size=batch_size)  # (batch_size,)
        # mode="clip" only skips numpy's bounds-check buffering: every idx is in range
        np.take(self.obs, idx, axis=0, out=out.obs, mode="clip")
        np.take(self.actions, idx, out=out.actions, mode="clip")
        np.take(self.rewards, idx, out=out.rewards, mode="clip")
        np.take(self.next_obs, idx, axis=0, out=out.next_obs, mode="clip")
        np.take(self.terminated, idx, out=out.terminated, mode="clip")
        np.take(self.truncated, idx, out=out.truncated, mode="clip")
        return out
