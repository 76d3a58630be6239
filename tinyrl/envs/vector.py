"""Vector environments: N copies of an env stepped together, with Gymnasium 1.x semantics.

``reset`` returns ``(obs, info)`` with obs of shape (num_envs, *obs_shape); ``step(actions)``
with actions of shape (num_envs,) returns arrays of shape (num_envs,) for reward,
terminated and truncated, and an info dict of arrays (key ``"_k"`` marks the envs that
reported key ``"k"``).

Autoreset mode ``NEXT_STEP`` (Gymnasium 1.x's default, the one used here unless asked):
when copy i ends at step t (terminated or truncated), step t returns its last
observation; the *next* call to ``step`` ignores action i, resets copy i and returns its
first observation with reward 0 and terminated = truncated = False. So a transition
``(obs[i], action[i], reward[i], next_obs[i])`` must be skipped when copy i was done at the
previous step. ``SyncVectorEnv`` also offers ``SAME_STEP``: copy i is reset within step
t, which returns the first observation of the new episode and puts the last one in
``info["final_obs"]`` (and its info in ``info["final_info"]``).

>>> from tinyrl.envs import CartPole
>>> envs = SyncVectorEnv([CartPole for _ in range(3)])
>>> obs, info = envs.reset(seed=0)                 # copy i is seeded with 0 + i
>>> obs.shape
(3, 4)
>>> obs, reward, terminated, truncated, info = envs.step(np.array([0, 1, 0]))
>>> reward.tolist(), terminated.tolist()
([1.0, 1.0, 1.0], [False, False, False])
"""

from __future__ import annotations

from enum import Enum

import numpy as np

from tinyrl._checks import check_choice, check_int, fail
from tinyrl.envs.spaces import Box, Discrete, MultiDiscrete

__all__ = ["AutoresetMode", "VectorEnv", "SyncVectorEnv", "batch_space", "check_vector_actions"]


class AutoresetMode(str, Enum):
    """When a vector env resets a finished copy (values as Gymnasium's ``AutoresetMode``)."""

    NEXT_STEP = "NextStep"
    SAME_STEP = "SameStep"


def batch_space(space, n: int):
    """The space of n stacked members of ``space`` (Gymnasium's ``batch_space``)."""
    if isinstance(space, Discrete) or (hasattr(space, "n") and not hasattr(space, "nvec")):
        if getattr(space, "start", 0) != 0:
            raise ValueError(f"batch_space: Discrete spaces must start at 0, got {space}")
        return MultiDiscrete([space.n] * n)
    if hasattr(space, "low"):
        return Box(
            np.repeat(space.low[None], n, axis=0),
            np.repeat(space.high[None], n, axis=0),
            dtype=space.dtype,
        )
    raise TypeError(f"batch_space: expected a Discrete or Box space, got {space}")


def check_vector_actions(
    actions, num_envs: int, n_actions: int, *, allow_bool: bool = False
) -> np.ndarray:
    """The actions of a batched ``Discrete(n_actions)`` env as an array of shape (num_envs,).

    The one check of tinyrl's native vector envs: integers in 0..n_actions-1 (bools too
    when ``allow_bool``), one per copy; anything else is a ``ValueError`` naming ``actions``.
    """
    actions = np.asarray(actions)
    if (
        actions.shape != (num_envs,)
        or actions.dtype.kind not in ("iub" if allow_bool else "iu")
        or actions.min() < 0
        or actions.max() > n_actions - 1
    ):
        values = ", ".join(str(a) for a in range(n_actions))
        choices = f"{{{values}}}" if n_actions <= 3 else f"0..{n_actions - 1}"
        raise ValueError(
            f"actions: expected integers in {choices} of shape ({num_envs},), "
            f"got {actions.dtype} array of shape {actions.shape}"
            f"{'' if actions.size == 0 else f' with values {np.unique(actions)[:5]}'}"
        )
    return actions


class VectorEnv:
    """Base class: ``num_envs``, ``single_*_space``, batched ``*_space``, ``reset``, ``step``."""

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP}
    num_envs: int
    render_mode = None
    spec = None
    _np_random = None

    @property
    def np_random(self) -> np.random.Generator:
        if self._np_random is None:
            self._np_random = np.random.default_rng()
        return self._np_random

    def _seed(self, seed):
        if seed is not None:
            self._np_random = np.random.default_rng(seed)

    @property
    def unwrapped(self):
        return self

    def close(self):
        """Close every copy."""

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def __repr__(self) -> str:
        return f"{type(self).__name__}(num_envs={self.num_envs})"


def _merge_info(infos) -> dict:
    """A list of per-copy info dicts as one dict of arrays with ``_key`` presence masks."""
    merged = {}
    for key in dict.fromkeys(k for info in infos for k in info):  # keys in first-seen order
        present = np.array([key in info for info in infos])
        values = [info.get(key) for info in infos]
        if all(isinstance(v, dict) for v, p in zip(values, present) if p):
            merged[key] = _merge_info([v if p else {} for v, p in zip(values, present)])
        elif all(
            isinstance(v, (bool, int, float, np.number, np.bool_))
            for v, p in zip(values, present)
            if p
        ):
            merged[key] = np.array([v if p else 0 for v, p in zip(values, present)])
        else:
            merged[key] = np.empty(len(infos), dtype=object)
            merged[key][:] = values
        merged["_" + key] = present
    return merged


class SyncVectorEnv(VectorEnv):
    """Step any envs one after another in this process (the generic vector env).

    Parameters
    ----------
    env_fns : sequence of callables
        Each returns a new env; all must have the same spaces.
    autoreset_mode : AutoresetMode or str, default NEXT_STEP
        ``"NextStep"`` or ``"SameStep"`` (see the module docstring).
    """

    def __init__(self, env_fns, *, autoreset_mode=AutoresetMode.NEXT_STEP):
        if callable(env_fns) or not len(env_fns):
            fail("env_fns", "a non-empty list of functions that make an env", env_fns)
        self.autoreset_mode = AutoresetMode(
            check_choice("autoreset_mode", autoreset_mode, [m.value for m in AutoresetMode])
        )
        self.envs = [fn() for fn in env_fns]
        first = self.envs[0]
        for i, env in enumerate(self.envs):
            if (
                env.observation_space != first.observation_space
                or env.action_space != first.action_space
            ):
                raise ValueError(
                    f"SyncVectorEnv: env {i} has spaces {env.observation_space}, "
                    f"{env.action_space}; env 0 has {first.observation_space}, "
                    f"{first.action_space}"
                )
        self.num_envs = len(self.envs)
        self.metadata = {**first.metadata, "autoreset_mode": self.autoreset_mode}
        self.single_observation_space, self.single_action_space = (
            first.observation_space,
            first.action_space,
        )
        self.observation_space = batch_space(first.observation_space, self.num_envs)
        self.action_space = batch_space(first.action_space, self.num_envs)
        self._needs_reset = np.zeros(self.num_envs, dtype=bool)

    def reset(self, *, seed=None, options=None):
        """Reset every copy; ``seed`` an int (copy i gets seed + i) or a list of seeds."""
        if not isinstance(seed, (list, tuple, np.ndarray)):
            seed = check_int("seed", seed, low=0, allow_none=True)
            seeds = [None if seed is None else seed + i for i in range(self.num_envs)]
        else:
            seeds = list(seed)
            if len(seeds) != self.num_envs:
                raise ValueError(
                    f"SyncVectorEnv.reset: expected {self.num_envs} seeds, got {len(seeds)}"
                )
        results = [env.reset(seed=s, options=options) for env, s in zip(self.envs, seeds)]
        self._needs_reset[:] = False
        return np.stack([obs for obs, _ in results]), _merge_info([info for _, info in results])

    def step(self, actions):
        actions = np.asarray(actions)
        if actions.shape[:1] != (self.num_envs,):
            raise ValueError(
                f"actions: expected an array of shape ({self.num_envs}, ...), "
                f"got shape {actions.shape}"
            )
        observations, rewards, terminateds, truncateds, infos = [], [], [], [], []
        for i, (env, action) in enumerate(zip(self.envs, actions)):  # one Python call per copy
            action = action.item() if action.ndim == 0 else action
            if self._needs_reset[i]:  # NEXT_STEP autoreset
                obs, info = env.reset()
                reward, terminated, truncated = 0.0, False, False
            else:
                obs, reward, terminated, truncated, info = env.step(action)
                if self.autoreset_mode is AutoresetMode.SAME_STEP and (terminated or truncated):
                    final_obs, final_info = obs, info
                    obs, info = env.reset()
                    info = {**info, "final_obs": final_obs, "final_info": final_info}
            observations.append(obs)
            rewards.append(reward)
            terminateds.append(terminated)
            truncateds.append(truncated)
            infos.append(info)
        terminated, truncated = np.array(terminateds, dtype=bool), np.array(truncateds, dtype=bool)
        if self.autoreset_mode is AutoresetMode.NEXT_STEP:
            self._needs_reset = terminated | truncated
        return (
            np.stack(observations),
            np.array(rewards, dtype=np.float64),
            terminated,
            truncated,
            _merge_info(infos),
        )

    def render(self):
        """A tuple with each copy's frame."""
        return tuple(env.render() for env in self.envs)

    def close(self):
        for env in self.envs:
            env.close()
