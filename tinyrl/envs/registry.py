"""The environment registry: ``register`` an id once, ``make`` it anywhere.

>>> from tinyrl.envs import make
>>> env = make("CartPole-v1")
>>> env                                   # TimeLimit comes from max_episode_steps
<TimeLimit<CartPole<CartPole-v1>>>
>>> env.spec.max_episode_steps, env.spec.reward_threshold
(500, 475.0)
>>> make("GridWorld-v0", layout="4x3").unwrapped.shape
(3, 4)

Ids follow Gymnasium's ``Name-vN`` convention. With gymnasium installed, ``import tinyrl.gym``
registers every id here as ``tinyrl/Name-vN`` in gymnasium's registry too (:mod:`tinyrl.gym`).
"""

from __future__ import annotations

import difflib
import importlib
import inspect
from collections.abc import Callable
from dataclasses import dataclass, field

from tinyrl._checks import ArgumentTypeError, check_int, check_number, fail

__all__ = ["EnvSpec", "register", "make", "registry", "spec", "closest_id"]


@dataclass
class EnvSpec:
    """How to build one registered environment.

    Attributes
    ----------
    id : str
        ``"Name-vN"``.
    entry_point : str or callable
        ``"module:ClassName"`` (imported on first ``make``) or a callable returning an env.
    max_episode_steps : int or None
        If set, ``make`` wraps the env in ``TimeLimit(env, max_episode_steps)``.
    reward_threshold : float or None
        The return at which the task counts as solved (e.g. 475 for CartPole-v1).
    kwargs : dict
        Default constructor arguments; ``make(id, **kwargs)`` overrides them.
    """

    id: str
    entry_point: str | Callable
    max_episode_steps: int | None = None
    reward_threshold: float | None = None
    kwargs: dict = field(default_factory=dict)

    def load(self) -> Callable:
        """The constructor named by ``entry_point``."""
        if callable(self.entry_point):
            return self.entry_point
        module, _, name = self.entry_point.partition(":")
        return getattr(importlib.import_module(module), name)


registry: dict[str, EnvSpec] = {}


def register(
    id: str, entry_point, *, max_episode_steps=None, reward_threshold=None, kwargs=None
) -> EnvSpec:
    """Add an environment to the registry (replacing an earlier one with the same id).

    Parameters
    ----------
    id : str
        ``"Name-vN"``, e.g. ``"GridWorld-v0"``.
    entry_point : str or callable
        ``"module:ClassName"`` or a callable taking the keyword arguments of ``make``.
    max_episode_steps : int, optional
        Episode length after which ``TimeLimit`` truncates.
    reward_threshold : float, optional
        The return that counts as solved.
    kwargs : dict, optional
        Default keyword arguments for the constructor.
    """
    if not isinstance(id, str) or "-v" not in id:
        fail("id", "a string 'Name-vN'", id)
    if not (callable(entry_point) or (isinstance(entry_point, str) and ":" in entry_point)):
        fail("entry_point", "a callable or a string 'module:Name'", entry_point)
    max_episode_steps = check_int("max_episode_steps", max_episode_steps, low=1, allow_none=True)
    reward_threshold = check_number("reward_threshold", reward_threshold, allow_none=True)
    if kwargs is not None and not isinstance(kwargs, dict):
        fail("kwargs", "a dict or None", kwargs, error=ArgumentTypeError)
    registry[id] = EnvSpec(id, entry_point, max_episode_steps, reward_threshold, dict(kwargs or {}))
    return registry[id]


def closest_id(text: str, ids) -> str | None:
    """The id of ``ids`` that ``text`` most likely meant: the same up to case, else the
    nearest by :func:`difflib.get_close_matches` on lower case; None if none is close.

    >>> closest_id("cartpole-v1", ["CartPole-v0", "CartPole-v1", "GridWorld-v0"])
    'CartPole-v1'
    >>> closest_id("Gridworld-v1", ["CartPole-v1", "GridWorld-v0"])
    'GridWorld-v0'
    """
    lower = {}
    for name in ids:
        lower.setdefault(name.lower(), name)
    key = text.lower()
    if key in lower:
        return lower[key]
    match = difflib.get_close_matches(key, list(lower), n=1, cutoff=0.6)
    return lower[match[0]] if match else None


def spec(id: str) -> EnvSpec:
    """The :class:`EnvSpec` registered under ``id`` (``"tinyrl/"`` prefix allowed)."""
    key = id.removeprefix("tinyrl/") if isinstance(id, str) else id
    if key not in registry:
        hint = (
            " (Gymnasium's own environments are made with gymnasium.make)"
            if isinstance(id, str) and "/" in id and not id.startswith("tinyrl/")
            else ""
        )
        guess = closest_id(id.removeprefix("tinyrl/"), registry) if isinstance(id, str) else None
        if guess is not None and not hint:  # a Gymnasium id is not a typo of a tinyrl one
            hint = f"; did you mean {guess!r}?"
        raise ValueError(
            f"make: no environment registered with id={id!r}; known ids: {sorted(registry)}{hint}"
        )
    return registry[key]


def check_options(name: str, constructor, options: dict) -> None:
    """A ``TypeError`` naming ``name`` and its options if ``options`` has a key that
    ``constructor`` does not take (rather than Python's ``__init__() got an unexpected
    keyword argument``, which names a class the user never wrote)."""
    try:
        parameters = inspect.signature(constructor).parameters
    except (TypeError, ValueError):  # no signature to read: let the call speak
        return
    kinds = (inspect.Parameter.POSITIONAL_OR_KEYWORD, inspect.Parameter.KEYWORD_ONLY)
    if any(p.kind is inspect.Parameter.VAR_KEYWORD for p in parameters.values()):
        return
    known = [n for n, p in parameters.items() if p.kind in kinds]
    unknown = sorted(set(options) - set(known))
    if unknown:
        raise TypeError(f"{name}: unknown option(s) {unknown}; its options are {known}")


def make(id: str, *, max_episode_steps=None, render_mode=None, **kwargs):
    """Build a registered environment.

    Parameters
    ----------
    id : str
        A registered id, e.g. ``"CartPole-v1"`` or ``"GridWorld-v0"``.
    max_episode_steps : int, optional
        Overrides the registered time limit (``TimeLimit`` wrapper).
    render_mode : {None, "ansi", "rgb_array"}, optional
        Passed to the constructor.
    **kwargs
        Constructor arguments, e.g. ``layout="4x3"`` for GridWorld.

    Returns
    -------
    Env
        The environment, wrapped in ``TimeLimit`` if a limit applies.
    """
    from tinyrl.envs.wrappers import TimeLimit  # wrappers import core only; no cycle at load time

    max_episode_steps = check_int("max_episode_steps", max_episode_steps, low=1, allow_none=True)
    env_spec = spec(id)
    arguments = {**env_spec.kwargs, **kwargs}
    if render_mode is not None:
        arguments["render_mode"] = render_mode
    entry = env_spec.load()
    check_options(id, entry, arguments)
    env = entry(**arguments)
    env.unwrapped.spec = EnvSpec(
        env_spec.id,
        env_spec.entry_point,
        max_episode_steps or env_spec.max_episode_steps,
        env_spec.reward_threshold,
        arguments,
    )
    limit = max_episode_steps or env_spec.max_episode_steps
    return TimeLimit(env, limit) if limit is not None else env
