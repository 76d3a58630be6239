"""The input checks of :class:`~tinyrl.agents.dqn.DQN`: its observation and action spaces.

Kept beside ``dqn.py`` so that the algorithm reads without them. ``check_spaces`` runs once,
when an agent is built (and in ``tinyrl train``, on the command line's env id);
each observation is checked by :func:`tinyrl._checks.check_observation` (cheap per step).
"""

from __future__ import annotations

from tinyrl._checks import check_int

__all__ = ["check_spaces"]


def check_spaces(observation_space, action_space) -> tuple[tuple, int, int]:
    """(obs_shape, n_actions, first action) of a Box observation / Discrete action space.

    Anything else is a ``TypeError`` that says what DQN needs; a bad ``n`` or ``start`` of
    the action space is a ``ValueError`` naming it.
    """
    n = getattr(action_space, "n", None)
    if n is None or getattr(action_space, "shape", ()) != ():
        raise TypeError(
            f"DQN needs a Discrete action space (one Q-value per action), got "
            f"{action_space!r}; for continuous actions use a policy-gradient agent"
        )
    shape = getattr(observation_space, "shape", None)
    if shape is None or len(shape) != 1 or not hasattr(observation_space, "low"):
        raise TypeError(
            f"DQN needs a Box observation space of shape (n_features,), got {observation_space!r}"
        )
    return (
        tuple(shape),
        check_int("action_space.n", n, low=1),
        check_int("action_space.start", getattr(action_space, "start", 0)),
    )
