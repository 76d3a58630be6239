"""Saving and loading a :class:`~tinyrl.agents.gail_agent.GAIL`: one ``.npz``, no pickle.

The file holds everything a run needs to go on:

- the PPO policy and critic, as :mod:`tinyrl.agents.ppo_files` writes them (``ppo/...``:
  the flat parameters, the observation statistics, the config, the step counts);
- the discriminator's weights and input scaling (``discriminator/...``);
- the expert's pairs (``expert/observations``, ``expert/actions``), so that no separate
  recording is needed to resume;
- the optimiser moments of PPO and of the discriminator (Adam's m, v and step count), the
  rollout in progress (PPO's buffer, each copy's time-horizon age, the pairs the
  discriminator will learn from), the random generators' states, and the
  :class:`~tinyrl.agents.gail.GAILConfig`, as JSON under ``__gail__``.

It is read with :func:`tinyrl.nn.serialization.load_npz` (``allow_pickle=False`` and its
checks); a file of another kind is one ``ValueError`` naming it and saying what it is (a PPO
or a cloning file: load it with ``PPO.load`` or ``BehaviouralCloning.load``). A loaded agent
continues exactly as the saved one would, wherever the save fell (same sampled actions,
same updates, bit for bit); PPO's own files keep less (no rollout, no Adam moments).
"""

from __future__ import annotations

import dataclasses
import zipfile

import numpy as np

from tinyrl.agents import ppo_files
from tinyrl.agents.demonstrations import Demonstrations
from tinyrl.agents.gail import GAILConfig
from tinyrl.nn.serialization import load_npz, save_npz

__all__ = ["save", "load", "FORMAT"]

FORMAT = "tinyrl-gail-1"
KEY = "__gail__"
_OTHERS = {  # a member name of another tinyrl file -> what it is and how to load it
    "__ppo__.npy": "a PPO saved by PPO.save (load it with PPO.load)",
    "__dqn__.npy": "a DQN saved by DQN.save (load it with DQN.load)",
    "__reinforce__.npy": "a REINFORCE agent saved by REINFORCE.save (REINFORCE.load)",
    "__architecture__.npy": "a network saved by Sequential.save (Sequential.load)",
    "meta.npy": "a clone saved by BehaviouralCloning.save (BehaviouralCloning.load)",
    "observations.npy": "demonstrations (load them with load_demonstrations)",
}


def _optimizer_state(prefix, optimizer, arrays) -> dict:
    """Adam's moments into ``arrays`` (``prefix/<param>/<m|v>``); its step count and lr."""
    for name, slot in optimizer.state.items():
        for key, value in slot.items():
            arrays[f"{prefix}/{name}/{key}"] = value
    return {"t": int(optimizer.t), "lr": float(optimizer.lr)}


def _restore_optimizer(prefix, optimizer, data, meta) -> None:
    state = {}
    for name, value in data.items():
        if name.startswith(prefix + "/"):
            param, key = name[len(prefix) + 1 :].rsplit("/", 1)
            state.setdefault(param, {})[key] = np.array(value)
    optimizer.state, optimizer.t, optimizer.lr = state, int(meta["t"]), float(meta["lr"])


def _rollout_state(ppo, arrays):
    """PPO's rollout buffer into ``arrays`` (``ppo_rollout/...``): its rows so far, each copy's
    time-horizon age and running return; None before the first step."""
    ro = ppo.rollout
    if ro is None:
        return None
    for name, value in vars(ro).items():
        if isinstance(value, np.ndarray):
            arrays[f"ppo_rollout/{name}"] = value
    for key, value in ro.return_rms.state().items():
        arrays[f"ppo_rollout/return_rms/{key}"] = value
    if ppo._last_raw is not None:
        arrays["ppo_last_raw"] = ppo._last_raw
    return {"num_envs": int(ppo.num_envs), "t": int(ro.t)}


def _restore_rollout(ppo, data, meta) -> None:
    if meta is None:
        return
    ppo._allocate(int(meta["num_envs"]))
    ro = ppo.rollout
    for name, value in vars(ro).items():
        if isinstance(value, np.ndarray):
            saved = data[f"ppo_rollout/{name}"]
            if saved.shape != value.shape:
                raise ValueError(
                    f"ppo_rollout/{name}: expected shape {value.shape}, got {saved.shape}"
                )
            value[...] = saved
    ro.return_rms.load_state(
        {k: data[f"ppo_rollout/return_rms/{k}"] for k in ("mean", "var", "count")}
    )
    ro.t = int(meta["t"])
    if "ppo_last_raw" in data:
        ppo._last_raw = np.array(data["ppo_last_raw"])


def save(agent, path) -> None:
    """Write ``agent`` (a GAIL) to ``path`` (see the module docstring)."""
    ppo_arrays, ppo_meta = ppo_files.contents(agent.ppo)
    arrays = {f"ppo/{k}": v for k, v in ppo_arrays.items()}
    disc = agent.discriminator
    arrays.update({f"discriminator/param/{k}": v for k, v in disc.net.parameters().items()})
    arrays["discriminator/mean"], arrays["discriminator/std"] = disc.mean, disc.std
    arrays["expert/observations"] = agent.demos.observations
    arrays["expert/actions"] = agent.demos.actions
    if agent._pairs:  # the rollout's pairs, for the discriminator's next update
        arrays["pairs/obs"] = np.stack([p[0] for p in agent._pairs])
        arrays["pairs/actions"] = np.stack([p[1] for p in agent._pairs])
    meta = {
        "format": FORMAT,
        "ppo": ppo_meta,
        "gail": dataclasses.asdict(agent.gail),
        "seed": agent.seed,
        "track": agent.demos.track,
        "laps": agent.demos.laps,
        "ppo_optimizer": _optimizer_state("ppo_adam", agent.ppo.optimizer, arrays),
        "discriminator_optimizer": _optimizer_state("discriminator_adam", disc.optimizer, arrays),
        "rollout": _rollout_state(agent.ppo, arrays),
        "gail_reward": [agent._reward_sum, agent._reward_count],
        "rngs": {
            "gail": agent.rng.bit_generator.state,
            "ppo_act": agent.ppo.rng.bit_generator.state,
            "ppo_batch": agent.ppo.batch_rng.bit_generator.state,
        },
    }
    save_npz(path, arrays, meta, key=KEY)


def _refuse_other_kinds(path) -> None:
    """A ``ValueError`` saying what the file is when it is another tinyrl file."""
    try:
        with zipfile.ZipFile(path) as archive:
            names = set(archive.namelist())
    except (OSError, zipfile.BadZipFile, ValueError):
        return  # load_npz says what is wrong with it
    if KEY + ".npy" in names:
        return
    for member, what in _OTHERS.items():
        if member in names:
            raise ValueError(f"{path}: expected a GAIL saved by GAIL.save, got {what}")


def load(cls, path):
    """The ``cls`` (GAIL) agent saved in ``path``; a ``ValueError`` naming it if it is not one."""
    from tinyrl.agents.ppo import PPO

    _refuse_other_kinds(path)
    nonfinite = tuple(f"ppo/{k}" for k in ppo_files.NONFINITE)
    data, meta = load_npz(path, key=KEY, allow_nonfinite=nonfinite)
    try:
        if not isinstance(meta, dict) or meta.get("format") != FORMAT:
            raise ValueError(f"format {meta.get('format') if isinstance(meta, dict) else meta!r}")
        ppo_data = {k[4:]: v for k, v in data.items() if k.startswith("ppo/")}
        ppo = ppo_files.from_contents(PPO, ppo_data, meta["ppo"], path)
        demos = Demonstrations(
            data["expert/observations"],
            data["expert/actions"],
            track=str(meta["track"]),
            laps=int(meta["laps"]),
        )
        agent = cls(
            ppo.observation_space,
            ppo.action_space,
            demos,
            config=ppo.config,
            gail=GAILConfig(**meta["gail"]),
            seed=meta["seed"],
        )
        agent.ppo = ppo
        disc = agent.discriminator
        disc.net.set_parameters(
            {
                k[len("discriminator/param/") :]: v
                for k, v in data.items()
                if k.startswith("discriminator/param/")
            }
        )
        disc.mean, disc.std = data["discriminator/mean"], data["discriminator/std"]
        _restore_optimizer("ppo_adam", ppo.optimizer, data, meta["ppo_optimizer"])
        _restore_optimizer(
            "discriminator_adam", disc.optimizer, data, meta["discriminator_optimizer"]
        )
        _restore_rollout(ppo, data, meta["rollout"])
        if "pairs/obs" in data:
            agent._pairs = list(zip(data["pairs/obs"], data["pairs/actions"]))
        agent._reward_sum, agent._reward_count = (
            float(meta["gail_reward"][0]),
            int(meta["gail_reward"][1]),
        )
        for rng, name in ((agent.rng, "gail"), (ppo.rng, "ppo_act"), (ppo.batch_rng, "ppo_batch")):
            rng.bit_generator.state = meta["rngs"][name]
    except (KeyError, TypeError, ValueError, AttributeError) as error:
        raise ValueError(
            f"{path}: expected a GAIL saved by GAIL.save, got {type(error).__name__}: {error}"
        ) from error
    return agent
