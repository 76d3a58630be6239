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
import zlib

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

    data, meta = _load_npz(path, key="__dqn__", allow_nonfinite=("obs_low", "obs_high"))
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
        raise ValueError(f"{path}: expected a DQN saved by DQN.save, got {type(error).__name__}: "
                         f"{error}") from error
    agent.epsilon = agent.exploration.rate(agent.steps)
    return agent


def _load_npz(path, *, key: str, allow_nonfinite=()) -> tuple[dict, object]:
    """(arrays, metadata) of an ``.npz`` holding JSON under ``key`` and finite float arrays
    (NaN or inf allowed only in the arrays named in ``allow_nonfinite``, e.g. a Box's bounds).

    Every way the file can be wrong (truncated, garbage, pickled objects, no or bad JSON,
    NaN weights) is one ``ValueError("<path>: expected ..., got ...")``; a missing file stays
    a ``FileNotFoundError``. The contract of ``tinyrl.nn.serialization.load_npz``, which
    can replace this function once both are on one branch.
    """
    def bad(expected, got, error=None):
        raise ValueError(f"{path}: expected {expected}, got {got}") from error

    try:
        with np.load(path, allow_pickle=False) as data:
            arrays = {name: data[name] for name in data.files}
    except (zipfile.BadZipFile, EOFError, zlib.error) as error:
        bad("an .npz file (a zip archive)", f"a truncated or damaged file ({error})", error)
    except ValueError as error:  # allow_pickle=False refused pickled bytes or an object array
        bad("an .npz file of arrays of numbers", f"pickled data or other bytes ({error})", error)
    except TypeError as error:  # a lone .npy array is no context manager
        bad("an .npz file (a zip archive)", "a single .npy array", error)
    if key not in arrays:
        bad(f"an .npz file with its {key!r} entry", f"the entries {sorted(arrays)[:8]}")
    try:
        metadata = json.loads(str(arrays.pop(key)))
    except ValueError as error:
        bad(f"JSON in {key!r}", f"something else ({error})", error)
    for name, array in arrays.items():
        if name not in allow_nonfinite and array.dtype.kind in "fc" and \
                not np.isfinite(array).all():
            bad(f"finite values in {name!r}", "NaN or inf")
    return arrays, metadata
