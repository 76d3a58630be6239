"""Wrappers that change what the agent observes.

- :class:`TransformObservation`: any function of the observation (e.g. crop and downsample).
- :class:`DiscretizeObservation`: a continuous Box into one Discrete index, for tabular
  Q-learning on CartPole (the tutorial's buckets).
- :class:`FrameStack`: the last k observations stacked (DQN on Atari stacks 4 frames).
- :class:`FrameDifference`: the difference of two consecutive frames (Pong from pixels:
  the difference shows the ball's motion, which one frame cannot).
- :class:`FlattenObservation`: a Box of any shape as one vector, for an MLP (highway-env's
  (vehicles, features) kinematics table into tinyrl's DQN).
"""

from __future__ import annotations

from collections import deque

import numpy as np

from tinyrl._checks import ArgumentTypeError, check_choice, check_int, fail
from tinyrl.envs.core import Wrapper
from tinyrl.envs.spaces import Box, Discrete

__all__ = [
    "TransformObservation",
    "DiscretizeObservation",
    "FrameStack",
    "FrameDifference",
    "FlattenObservation",
]


class _ObservationWrapper(Wrapper):
    """Apply ``self.observation(obs)`` to what ``reset`` and ``step`` return."""

    def reset(self, *, seed=None, options=None):
        obs, info = self.env.reset(seed=seed, options=options)
        return self.observation(obs), info

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        return self.observation(obs), reward, terminated, truncated, info

    def observation(self, obs):
        raise NotImplementedError


class TransformObservation(_ObservationWrapper):
    """Observe ``func(obs)``.

    Parameters
    ----------
    env : Env
    func : callable
        Maps an observation to the new observation (must return a fresh array).
    observation_space : Space, optional
        The space of ``func``'s outputs; default the env's (when ``func`` keeps it).

    >>> from tinyrl.envs import CartPole
    >>> env = TransformObservation(CartPole(), lambda obs: obs[[0, 2]],
    ...                            Box(-5.0, 5.0, shape=(2,)))
    >>> env.reset(seed=0)[0].shape
    (2,)
    """

    def __init__(self, env, func, observation_space=None):
        super().__init__(env)
        if not callable(func):
            fail("func", "a callable", func, error=ArgumentTypeError)
        self.func = func
        if observation_space is not None:
            self.observation_space = observation_space

    def observation(self, obs):
        return self.func(obs)


class DiscretizeObservation(_ObservationWrapper):
    """Cut each coordinate of a Box observation into equal buckets; observe one index.

    Coordinate i is clipped to ``[low[i], high[i]]`` and falls into bucket
    ``floor(buckets[i] * (x_i - low_i) / (high_i - low_i))`` (the top edge goes to the
    last bucket); the observation is the flat index of the bucket tuple in C order,
    ``Discrete(prod(buckets))`` (the same rule as Gymnasium's ``DiscretizeObservation``).
    A coordinate with 1 bucket is ignored.

    ``rule="round"`` is the GameDev Academy tutorial's ``discretize_state`` instead:
    bucket ``round((buckets[i] - 1) * (x_i - low_i) / (high_i - low_i))``, whose two end
    buckets are half as wide as the others (the same cells as ``"floor"`` over bounds
    widened by half a bucket on each side).

    Parameters
    ----------
    env : Env
        An env with a Box observation space of shape (d,).
    buckets : int or sequence of d ints
        Buckets per coordinate, each >= 1.
    low, high : float or sequence of d floats, optional
        Bounds; default the observation space's (they must then be finite where
        ``buckets > 1``).
    rule : {"floor", "round"}
        Equal-width buckets (default), or the tutorial's rounding.

    Examples
    --------
    The tutorial's setting for tabular Q-learning on CartPole: ignore the cart, 6 buckets
    for the pole angle, 12 for its angular velocity, the velocities bounded by hand to
    +-0.5 m/s and +-50 degrees/s (Q-table of shape (1, 1, 6, 12, 2) = 72 states x 2).

    >>> import math
    >>> from tinyrl.envs import make
    >>> env = make("CartPole-v1")
    >>> space = env.observation_space
    >>> high = [space.high[0], 0.5, space.high[2], math.radians(50)]
    >>> env = DiscretizeObservation(env, buckets=(1, 1, 6, 12), low=[-h for h in high], high=high)
    >>> env.observation_space
    Discrete(72)
    >>> obs, info = env.reset(seed=0)
    >>> obs, env.bucket_of(obs)     # (x, x_dot, theta, theta_dot) buckets: pole near upright
    (29, (0, 0, 2, 5))
    """

    RULES = ("floor", "round")

    def __init__(self, env, buckets, low=None, high=None, rule="floor"):
        self.rule = check_choice("rule", rule, self.RULES)
        super().__init__(env)
        space = env.observation_space
        if not (hasattr(space, "low") and hasattr(space, "high")) or len(space.shape) != 1:
            raise TypeError(
                "DiscretizeObservation: env needs a Box observation space of shape "
                f"(d,), got {space}"
            )
        d = space.shape[0]
        given = np.asarray(buckets)
        if given.shape not in ((), (d,)) or given.dtype.kind not in "iu" or np.any(given < 1):
            fail("buckets", f"an int or {d} ints (one per coordinate), each >= 1", buckets)
        self.buckets = np.broadcast_to(given, (d,)).astype(np.int64)
        self.low = np.broadcast_to(
            np.asarray(space.low if low is None else low, dtype=np.float64), (d,)
        ).copy()
        self.high = np.broadcast_to(
            np.asarray(space.high if high is None else high, dtype=np.float64), (d,)
        ).copy()
        used = self.buckets > 1
        bounds = f"low={self.low.tolist()}, high={self.high.tolist()}"
        if not np.all(np.isfinite(self.low[used]) & np.isfinite(self.high[used])):
            raise ValueError(
                "low, high: expected finite bounds for every coordinate with more "
                f"than one bucket (pass low=..., high=...), got {bounds}"
            )
        if np.any(self.low[used] >= self.high[used]):
            raise ValueError(f"low, high: expected low < high, got {bounds}")
        self.low[~used], self.high[~used] = 0.0, 1.0  # any finite interval
        self._width = (self.high - self.low) / self.buckets  # (d,) bucket widths
        self.observation_space = Discrete(int(np.prod(self.buckets)))

    def bucket_of(self, obs) -> tuple:
        """The bucket tuple of a flat index (an observation of this wrapper)."""
        return tuple(int(i) for i in np.unravel_index(int(obs), tuple(self.buckets)))

    def observation(self, obs) -> int:
        return int(self.indices(obs))

    def indices(self, obs) -> np.ndarray:
        """The flat bucket index of each observation: obs of shape (..., d) -> (...) ints.

        What ``observation`` returns, for a batch at once (e.g. a vector env's (N, d)).
        """
        x = np.clip(np.asarray(obs, dtype=np.float64), self.low, self.high)  # (..., d)
        if self.rule == "round":  # tutorial: round((b - 1) * scaling), scaling in [0, 1]
            scaling = (x - self.low) / (self.high - self.low)
            index = np.rint((self.buckets - 1) * scaling).astype(np.int64)
        else:
            index = np.minimum(((x - self.low) / self._width).astype(np.int64), self.buckets - 1)
        return np.ravel_multi_index(np.moveaxis(index, -1, 0), self.buckets)


class FrameStack(_ObservationWrapper):
    """The last ``stack_size`` observations, oldest first: shape ``(stack_size, *obs_shape)``.

    As Gymnasium's ``FrameStackObservation``: after ``reset`` the stack is padded with
    copies of the first observation (``padding="reset"``) or with zeros (``"zero"``).

    Parameters
    ----------
    env : Env
        An env with a Box observation space.
    stack_size : int
        Number of observations stacked, >= 1.
    padding : {"reset", "zero"}, default "reset"

    >>> from tinyrl.envs import CartPole
    >>> env = FrameStack(CartPole(), 4)
    >>> env.reset(seed=0)[0].shape
    (4, 4)
    """

    def __init__(self, env, stack_size: int, *, padding: str = "reset"):
        super().__init__(env)
        stack_size = check_int("stack_size", stack_size, low=1)
        padding = check_choice("padding", padding, ("reset", "zero"))
        space = env.observation_space
        if not hasattr(space, "low"):
            raise TypeError(f"FrameStack: env needs a Box observation space, got {space}")
        self.stack_size, self.padding = int(stack_size), padding
        low = np.repeat(space.low[None], self.stack_size, axis=0)  # (k, *obs_shape)
        high = np.repeat(space.high[None], self.stack_size, axis=0)
        self.observation_space = Box(low, high, dtype=space.dtype)
        self._frames = deque(maxlen=self.stack_size)

    def reset(self, *, seed=None, options=None):
        obs, info = self.env.reset(seed=seed, options=options)
        pad = obs if self.padding == "reset" else np.zeros_like(obs)
        self._frames.extend([pad] * (self.stack_size - 1))
        return self.observation(obs), info

    def observation(self, obs):
        self._frames.append(obs)
        return np.stack(self._frames)  # fresh (k, *obs_shape)


class FrameDifference(_ObservationWrapper):
    """Observe ``frame_t - frame_{t-1}`` (zeros on the first step), as float32.

    The input of the lecture's Pong agent: one frame shows where the ball is, the
    difference of two shows where it goes.

    Parameters
    ----------
    env : Env
        An env with a bounded Box observation space (e.g. frames of shape (H, W)).
    dtype : numpy dtype, default float32
        Signed dtype of the differences (uint8 frames cannot hold negative values).
    """

    def __init__(self, env, *, dtype=np.float32):
        super().__init__(env)
        space = env.observation_space
        if not hasattr(space, "low"):
            raise TypeError(f"FrameDifference: env needs a Box observation space, got {space}")
        span = space.high.astype(np.float64) - space.low.astype(np.float64)
        self.dtype = np.dtype(dtype)
        self.observation_space = Box(-span, span, dtype=self.dtype)
        self._previous = None

    def reset(self, *, seed=None, options=None):
        obs, info = self.env.reset(seed=seed, options=options)
        self._previous = np.asarray(obs, dtype=self.dtype)
        return np.zeros_like(self._previous), info

    def observation(self, obs):
        current = np.asarray(obs, dtype=self.dtype)
        difference, self._previous = current - self._previous, current
        return difference


class FlattenObservation(_ObservationWrapper):
    """Observe ``obs.ravel()`` as float32: a Box of shape (d1, d2, ...) becomes (d1 * d2 * ...,).

    Works on tinyrl's and on gymnasium's envs (any ``observation_space`` with ``low``,
    ``high`` and ``shape``), e.g. highway-env's ``highway-fast-v0``, whose (5, 5) table of
    nearby vehicles becomes 25 inputs for :class:`tinyrl.agents.DQN`.

    >>> from tinyrl.envs import CartPole
    >>> FlattenObservation(CartPole()).observation_space.shape
    (4,)
    """

    def __init__(self, env):
        super().__init__(env)
        space = env.observation_space
        if not all(hasattr(space, name) for name in ("low", "high", "shape")):
            fail("env", "an env with a Box observation space", space, error=ArgumentTypeError)
        low = np.asarray(space.low, dtype=np.float32).ravel()
        high = np.asarray(space.high, dtype=np.float32).ravel()
        self.observation_space = Box(low, high, dtype=np.float32)

    def observation(self, obs):
        return np.asarray(obs, dtype=np.float32).ravel()  # (n,), a fresh array
