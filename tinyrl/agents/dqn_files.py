"""Saving and loading a :class:`~tinyrl.agents.dqn.DQN`: one ``.npz`` of JSON metadata and weights.

:meth:`DQN.save <tinyrl.agents.dqn.DQN.save>` and :meth:`DQN.load <tinyrl.agents.dqn.DQN.load>`
call these. The file holds ``__dqn__`` (the config, the action space and the step counts as
JSON), ``obs_low`` / ``obs_high`` (the observation space) and both networks' weights under
``q/`` and ``target/``; it is read with ``allow_pickle=False``, and any file that is not such
an ``.npz`` (truncated, garbage, pickled, bad JSON, NaN weights) is one ``ValueError`` that
names it: the checks of :func:`tinyrl.nn.serialization.load_npz`, shared with the networks.
The metadata is checked before anything is built from it: the weights' shapes against the
layer sizes (so a file cannot make ``load`` build huge networks), the step counts as ints
>= 0, the config by :class:`DQNConfig` (a replay memory too large for the machine is refused
by :class:`~tinyrl.agents.replay.ReplayBuffer` before it allocates).
"""

from __future__ import annotations

import dataclasses

from tinyrl._checks import check_int
from tinyrl.agents.dqn_config import DQNConfig
from tinyrl.nn.serialization import load_npz, save_npz

__all__ = ["save", "load"]


def save(agent, path) -> None:
    """Write ``agent`` (a DQN) to ``path`` (see the module docstring)."""
    space = agent.observation_space
    meta = {
        "config": dataclasses.asdict(agent.config),
        "n_actions": agent.n_actions,
        "first_action": agent._first_action,
        "steps": agent.steps,
        "updates": agent.updates,
        "seed": agent.seed,
    }
    arrays = {f"q/{k}": v for k, v in agent.q_network.parameters().items()}
    arrays.update({f"target/{k}": v for k, v in agent.target_network.parameters().items()})
    save_npz(path, {"obs_low": space.low, "obs_high": space.high, **arrays}, meta, key="__dqn__")


def load(cls, path):
    """The ``cls`` (DQN) agent saved in ``path``; a ``ValueError`` naming it if it is not one."""
    from tinyrl.envs.spaces import Box, Discrete

    data, meta = load_npz(path, key="__dqn__", allow_nonfinite=("obs_low", "obs_high"))
    try:
        config = DQNConfig(**{**meta["config"], "hidden": tuple(meta["config"]["hidden"])})
        n_actions = check_int("n_actions", meta["n_actions"], low=1)
        _check_shapes(data, [*data["obs_low"].shape, *config.hidden, n_actions])
        steps = check_int("steps", meta["steps"], low=0)
        updates = check_int("updates", meta["updates"], low=0)
        agent = cls(
            Box(data["obs_low"], data["obs_high"], dtype=data["obs_low"].dtype),
            Discrete(n_actions, start=meta["first_action"]),
            config=config,
            seed=meta["seed"],
        )
        for prefix, net in (("q/", agent.q_network), ("target/", agent.target_network)):
            net.set_parameters(
                {k[len(prefix) :]: v for k, v in data.items() if k.startswith(prefix)}
            )
        agent.steps, agent.updates = steps, updates
        agent.epsilon = agent.exploration.rate(steps)
    except (KeyError, TypeError, ValueError, MemoryError) as error:
        raise ValueError(
            f"{path}: expected a DQN saved by DQN.save, got {type(error).__name__}: {error}"
        ) from error
    return agent


def _check_shapes(data: dict, sizes: list) -> None:
    """The weights under ``q/`` and ``target/`` must have the shapes of an MLP of ``sizes``.

    Compared as sets of shapes, before any network is built (their names are compared once
    the networks exist); ``sizes`` (n_features, *hidden, n_actions) come from the metadata.
    """
    layers = list(zip(sizes, sizes[1:]))
    expected = sorted([(n_in, n_out) for n_in, n_out in layers] + [(n,) for _, n in layers])
    for prefix in ("q/", "target/"):
        got = sorted(a.shape for name, a in data.items() if name.startswith(prefix))
        if got != expected:
            raise ValueError(
                f"{prefix}: expected weights of the shapes {expected} of the layer sizes "
                f"{sizes}, got the shapes {got}"
            )
