"""The environment interface (Gymnasium 1.x's, exactly) and the wrapper base class.

The agent-environment loop of the lectures::

    obs, info = env.reset(seed=0)
    while True:
        action = agent.act(obs)
        obs, reward, terminated, truncated, info = env.step(action)
        if terminated or truncated:         # terminated: the MDP ended (pole fell, exit reached)
            break                           # truncated: cut off from outside (time limit)

``terminated`` and ``truncated`` are kept apart because a learning target must bootstrap
from the next state after a truncation but not after a termination.

Differences from Gymnasium, all stricter: an action outside ``action_space`` raises
``ValueError`` (Gymnasium asserts), and stepping before ``reset`` or after the episode ended
raises :class:`ResetNeeded` (Gymnasium only warns, and the step is undefined behaviour).
"""

from __future__ import annotations

import numpy as np

from tinyrl._checks import ArgumentTypeError, check_choice, check_int, fail

__all__ = ["Env", "Wrapper", "ResetNeeded"]


class ResetNeeded(ValueError):
    """``step`` was called before ``reset`` or after the episode had ended."""


class Env:
    """Base class of every tinyrl environment.

    Subclasses set ``action_space``, ``observation_space`` and ``metadata`` and implement
    ``reset`` (starting with ``super().reset(seed=seed)``) and ``step``.

    Attributes
    ----------
    action_space, observation_space : Space
        What ``step`` accepts and what ``reset`` / ``step`` return.
    metadata : dict
        ``"render_modes"`` lists the modes ``render_mode`` may take; ``"render_fps"``.
    render_mode : {None, "ansi", "rgb_array"}
        Set at construction; ``render()`` returns a string or an (H, W, 3) uint8 array.
    spec : EnvSpec or None
        Filled in by :func:`tinyrl.envs.make`.
    np_random : numpy.random.Generator
        The environment's generator. ``reset(seed=s)`` sets it to ``default_rng(s)``, the
        same generator Gymnasium builds, so the same seed draws the same numbers.
    """

    metadata: dict = {"render_modes": []}
    render_mode = None
    spec = None
    action_space = None
    observation_space = None
    _np_random = None
    _np_random_seed = None

    @property
    def np_random(self) -> np.random.Generator:
        if self._np_random is None:
            self._np_random_seed = int(np.random.SeedSequence().entropy % 2**32)
            self._np_random = np.random.default_rng(self._np_random_seed)
        return self._np_random

    @np_random.setter
    def np_random(self, generator: np.random.Generator):
        self._np_random = generator
        self._np_random_seed = -1  # Gymnasium's marker for "set by hand"

    @property
    def np_random_seed(self) -> int:
        """The seed of ``np_random`` (-1 if the generator was assigned directly)."""
        _ = self.np_random  # the property seeds a generator on first use, as Gymnasium's does
        return self._np_random_seed

    def reset(self, *, seed=None, options=None):
        """Start an episode; returns ``(obs, info)``. Seeds ``np_random`` when ``seed`` is given."""
        if seed is not None:
            seed = check_int("seed", seed, low=0, allow_none=True)
            self._np_random = np.random.default_rng(seed)
            self._np_random_seed = seed

    def step(self, action):
        """Take ``action``; returns ``(obs, reward, terminated, truncated, info)``."""
        raise NotImplementedError

    def render(self):
        """The current frame in ``render_mode`` (None when ``render_mode`` is None)."""
        return None

    def close(self):
        """Release resources (nothing to release for the NumPy-drawn tinyrl envs)."""

    @property
    def unwrapped(self) -> Env:
        """The innermost environment, below all wrappers."""
        return self

    def get_wrapper_attr(self, name: str):
        """Attribute ``name`` of the outermost wrapper (or env) that has it."""
        return getattr(self, name)

    def _check_render_mode(self, render_mode):
        self.render_mode = check_choice(
            "render_mode", render_mode, [None, *self.metadata["render_modes"]]
        )

    def _refuse_action(self, action):
        """Raise the ValueError of a step with an action outside ``action_space``."""
        fail("action", f"an action in the action space {self.action_space}", action)

    def __str__(self) -> str:
        name = type(self).__name__
        return f"<{name}<{self.spec.id}>>" if self.spec is not None else f"<{name} instance>"

    def __repr__(self) -> str:
        return str(self)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False


class Wrapper(Env):
    """Change one aspect of an environment and pass everything else through.

    As in Gymnasium, a subclass overrides ``reset`` / ``step`` (calling ``self.env``) and may
    set its own ``observation_space``, ``action_space`` or ``metadata``; other attributes of
    the wrapped env are reached through ``env.unwrapped`` or ``env.get_wrapper_attr(name)``.
    """

    def __init__(self, env: Env):
        if not hasattr(env, "reset") or not hasattr(env, "step"):
            fail("env", "an environment with reset and step", env, error=ArgumentTypeError)
        self.env = env
        self._action_space = None
        self._observation_space = None
        self._metadata = None

    # spaces and metadata: the wrapper's own if set, else the wrapped env's
    @property
    def action_space(self):
        return self.env.action_space if self._action_space is None else self._action_space

    @action_space.setter
    def action_space(self, space):
        self._action_space = space

    @property
    def observation_space(self):
        return (
            self.env.observation_space
            if self._observation_space is None
            else self._observation_space
        )

    @observation_space.setter
    def observation_space(self, space):
        self._observation_space = space

    @property
    def metadata(self):
        return self.env.metadata if self._metadata is None else self._metadata

    @metadata.setter
    def metadata(self, value):
        self._metadata = value

    @property
    def render_mode(self):
        return self.env.render_mode

    @property
    def spec(self):
        return self.env.spec

    @property
    def np_random(self):
        return self.env.np_random

    @np_random.setter
    def np_random(self, generator):
        self.env.np_random = generator

    @property
    def np_random_seed(self):
        return self.env.np_random_seed

    @property
    def unwrapped(self) -> Env:
        return self.env.unwrapped

    def get_wrapper_attr(self, name: str):
        if name in dir(self):
            return getattr(self, name)
        return self.env.get_wrapper_attr(name)

    def reset(self, *, seed=None, options=None):
        return self.env.reset(seed=seed, options=options)

    def step(self, action):
        return self.env.step(action)

    def render(self):
        return self.env.render()

    def close(self):
        return self.env.close()

    def __str__(self) -> str:
        return f"<{type(self).__name__}{self.env}>"

    def __repr__(self) -> str:
        return str(self)
