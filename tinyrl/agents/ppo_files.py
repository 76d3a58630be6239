"""Saving and loading a :class:`~tinyrl.agents.ppo.PPO`: one ``.npz`` of JSON metadata and arrays.

The file holds ``__ppo__`` (the config, the action space, step counts, seed as JSON), the
observation space's bounds, the flat parameter vector ``theta`` (both networks and log
sigma) and the observation statistics; it is read by
:func:`tinyrl.nn.serialization.load_npz` (``allow_pickle=False``, its checks), and any file
that is not such an ``.npz`` is one ``ValueError`` naming it. The rollout in progress and
Adam's moments are not saved: a loaded agent acts like the saved one.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from tinyrl._checks import check_int
from tinyrl.agents.ppo_config import PPOConfig
from tinyrl.nn.serialization import load_npz, save_npz

__all__ = ["save", "load", "contents", "from_contents", "NONFINITE"]

_STATS = ("obs_rms",)
NONFINITE = ("obs_low", "obs_high", "act_low", "act_high")  # a Box's bounds may be infinite


def save(agent, path) -> None:
    """Write ``agent`` (a PPO) to ``path`` (see the module docstring)."""
    arrays, meta = contents(agent)
    save_npz(path, arrays, meta, key="__ppo__")


def contents(agent) -> tuple[dict, dict]:
    """The arrays and the JSON metadata :func:`save` writes (GAIL's file holds them too)."""
    spec, space = agent.spec, agent.observation_space
    meta = {
        "config": dataclasses.asdict(agent.config),
        "discrete": spec.discrete,
        "start": spec.start,
        "size": spec.size,
        "action_dtype": spec.dtype.name,
        "steps": agent.steps,
        "updates": agent.updates,
        "seed": agent.seed,
    }
    arrays = {"obs_low": space.low, "obs_high": space.high, "theta": agent.theta}
    if not spec.discrete:
        arrays.update(act_low=spec.low, act_high=spec.high)
    for name in _STATS:
        for key, value in getattr(agent, name).state().items():
            arrays[f"{name}/{key}"] = value
    return arrays, meta


def load(cls, path):
    """The ``cls`` (PPO) agent saved in ``path``; a ``ValueError`` naming it if it is not one."""
    data, meta = load_npz(path, key="__ppo__", allow_nonfinite=NONFINITE)
    return from_contents(cls, data, meta, path)


def from_contents(cls, data, meta, path):
    """The agent of :func:`contents`' ``data`` and ``meta`` read from ``path`` (for errors)."""
    from tinyrl.envs.spaces import Box, Discrete

    try:
        config = PPOConfig(**{**meta["config"], "hidden": tuple(meta["config"]["hidden"])})
        size = check_int("size", meta["size"], low=1)
        if meta["discrete"]:
            actions = Discrete(size, start=meta["start"])
        else:
            low, high = data["act_low"], data["act_high"]
            actions = Box(low, high, dtype=np.dtype(meta["action_dtype"]))
        observations = Box(data["obs_low"], data["obs_high"], dtype=data["obs_low"].dtype)
        agent = cls(observations, actions, config=config, seed=meta["seed"])
        if data["theta"].shape != agent.theta.shape:
            raise ValueError(
                f"theta: expected {agent.theta.shape[0]} parameters, "
                f"got shape {data['theta'].shape}"
            )
        agent.theta[...] = data["theta"]
        for name in _STATS:
            getattr(agent, name).load_state(
                {k: data[f"{name}/{k}"] for k in ("mean", "var", "count")}
            )
        agent.steps = check_int("steps", meta["steps"], low=0)
        agent.updates = check_int("updates", meta["updates"], low=0)
    except (KeyError, TypeError, ValueError, MemoryError) as error:
        raise ValueError(
            f"{path}: expected a PPO saved by PPO.save, got {type(error).__name__}: {error}"
        ) from error
    return agent
