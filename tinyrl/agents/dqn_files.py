"""Saving and loading a :class:`~tinyrl.agents.dqn.DQN`: one ``.npz`` of JSON metadata and weights.

:meth:`DQN.save <tinyrl.agents.dqn.DQN.save>` and :meth:`DQN.load <tinyrl.agents.dqn.DQN.load>`
call these. The file holds ``__dqn__`` (the config, the action space and the step counts as
JSON), ``obs_low`` / ``obs_high`` (the observation space) and both networks' weights under
``q/`` and ``target/``; it is read with ``allow_pickle=False``, and any file that is not such
an ``.npz`` (truncated, garbage, pickled, bad JSON, NaN weights) is one ``ValueError`` that
names it.
"""
from __future__ import annotations

import dataclasses
import json
import zipfile

import numpy as np

from tinyrl.agents.dqn_config import DQNConfig

__all__ = ["save", "load"]


def save(agent, path) -> None:
    """Write ``agent`` (a DQN) to ``path`` (see the module docstring)."""
    space = agent.observation_space
    meta = {"config": dataclasses.asdict(agent.config), "n_actions": agent.n_actions,
            "first_action": agent._first_action, "steps": agent.steps,
            "updates": agent.updates, "seed": agent.seed}
    arrays = {f"q/{k}": v for k, v in agent.q_network.parameters().items()}
    arrays.update({f"target/{k}": v for k, v in agent.target_network.parameters().items()})
    np.savez(path, __dqn__=np.array(json.dumps(meta)), obs_low=space.low, obs_high=space.high,
             **arrays)


def load(cls, path):
    """The ``cls`` (DQN) agent saved in ``path``; a ``ValueError`` naming it if it is not one."""
    from tinyrl.envs.spaces import Box, Discrete

    meta, data = _read_npz(path, "__dqn__", allow_inf=("obs_low", "obs_high"))
    try:
        config = DQNConfig(**{**meta["config"], "hidden": tuple(meta["config"]["hidden"])})
        agent = cls(Box(data["obs_low"], data["obs_high"], dtype=data["obs_low"].dtype),
                    Discrete(meta["n_actions"], start=meta["first_action"]),
                    config=config, seed=meta["seed"])
        for prefix, net in (("q/", agent.q_network), ("target/", agent.target_network)):
            net.set_parameters({k[len(prefix):]: v for k, v in data.items()
                                if k.startswith(prefix)})
        agent.steps, agent.updates = meta["steps"], meta["updates"]
    except (KeyError, TypeError, ValueError) as error:
        raise ValueError(f"{path}: not a DQN saved by DQN.save ({type(error).__name__}: "
                         f"{error})") from error
    agent.epsilon = agent.exploration.rate(agent.steps)
    return agent


def _read_npz(path, meta_key: str, allow_inf=()) -> tuple[dict, dict]:
    """(metadata, arrays) of an ``.npz`` holding JSON under ``meta_key`` and finite arrays
    (infinite values allowed in the arrays named in ``allow_inf``, e.g. a Box's bounds).

    A truncated or garbage file, a pickle inside, bad JSON or NaN weights raise one
    ``ValueError`` naming the file and what is wrong; a missing file stays a
    ``FileNotFoundError``.
    """
    try:
        with np.load(path, allow_pickle=False) as data:
            arrays = {k: data[k] for k in data.files}
    except FileNotFoundError:
        raise
    except (OSError, EOFError, zipfile.BadZipFile, ValueError) as error:
        what = ("it holds pickled data, which tinyrl never writes (loading it could run code)"
                if "Object arrays" in str(error) else "it is truncated or not an .npz file")
        raise ValueError(f"{path}: {what} ({type(error).__name__}: {error})") from error
    try:
        meta = json.loads(str(arrays.pop(meta_key)))
    except (KeyError, ValueError) as error:
        raise ValueError(f"{path}: no valid JSON metadata {meta_key!r} ({type(error).__name__}: "
                         f"{error})") from error
    if not isinstance(meta, dict):
        raise ValueError(f"{path}: the metadata {meta_key!r} is a JSON {type(meta).__name__}, "
                         f"not an object")
    bad = [k for k, a in arrays.items() if a.dtype.kind in "fc" and
           (np.isnan(a).any() or (k not in allow_inf and np.isinf(a).any()))]
    if bad:
        raise ValueError(f"{path}: {', '.join(bad)} hold NaN or infinite values")
    return meta, arrays
