"""Gymnasium interop (extra ``gym``): a tinyrl env seen as a ``gymnasium.Env``.

:class:`GymnasiumEnv` adapts a tinyrl env (same dynamics, same generator, gymnasium's
spaces), and :func:`register_gymnasium_envs` registers every tinyrl id in gymnasium's
registry as ``tinyrl/<id>``. Importing this module registers nothing: the plugin module
:mod:`tinyrl.gym` does that when it is imported, the way Gymnasium's own plugins do
(``import ale_py``)::

    import gymnasium
    import tinyrl.gym
    gymnasium.register_envs(tinyrl.gym)
    env = gymnasium.make("tinyrl/CartPole-v1")

>>> from tinyrl.envs import CartPole
>>> env = GymnasiumEnv(CartPole())
>>> env.action_space
Discrete(2)
>>> obs, info = env.reset(seed=0)

``gymnasium.utils.env_checker.check_env`` accepts the adapted envs.

The other direction needs no adapter: tinyrl's wrappers, vector envs and agents only use
the Gymnasium API and duck-typed spaces (``.n``, ``.shape``, ``.low``, ``.high``), so a
gymnasium env can be passed to them as it is.
"""

from __future__ import annotations

try:
    import gymnasium
except ImportError as error:  # pragma: no cover - depends on the install
    raise ImportError(
        'tinyrl.envs.interop needs gymnasium: pip install ".[gym]" from a clone'
    ) from error

from tinyrl.envs import spaces
from tinyrl.envs.registry import registry

__all__ = ["GymnasiumEnv", "to_gymnasium_space", "make_gymnasium_env", "register_gymnasium_envs"]

PREFIX = "tinyrl/"


def to_gymnasium_space(space):
    """The ``gymnasium.spaces`` equivalent of a tinyrl space."""
    if isinstance(space, spaces.Discrete):
        return gymnasium.spaces.Discrete(space.n, start=space.start)
    if isinstance(space, spaces.Box):
        return gymnasium.spaces.Box(space.low, space.high, shape=space.shape, dtype=space.dtype)
    if isinstance(space, spaces.MultiDiscrete):
        return gymnasium.spaces.MultiDiscrete(space.nvec)
    if isinstance(space, gymnasium.spaces.Space):
        return space
    raise TypeError(
        f"to_gymnasium_space: expected a tinyrl Discrete, Box or MultiDiscrete space, got {space!r}"
    )


class GymnasiumEnv(gymnasium.Env):
    """A tinyrl env seen as a ``gymnasium.Env``: same dynamics and generator, gymnasium spaces.

    Parameters
    ----------
    env : tinyrl.envs.Env
        The env to adapt (usually unwrapped: gymnasium adds its own ``TimeLimit``).
    """

    def __init__(self, env):
        self.env = env
        self.action_space = to_gymnasium_space(env.action_space)
        self.observation_space = to_gymnasium_space(env.observation_space)
        self.metadata = dict(env.metadata)
        self.render_mode = env.render_mode

    # Gymnasium (and its env checker) reads the generator as ``_np_random``: share the
    # tinyrl env's, so seeding either side seeds both.
    @property
    def _np_random(self):
        return self.env.unwrapped._np_random

    @_np_random.setter
    def _np_random(self, generator):
        if generator is not None:
            self.env.unwrapped.np_random = generator

    @property
    def _np_random_seed(self):
        return self.env.unwrapped._np_random_seed

    @_np_random_seed.setter
    def _np_random_seed(self, seed):
        pass  # kept by the tinyrl env itself

    def reset(self, *, seed=None, options=None):
        return self.env.reset(seed=seed, options=options)

    def step(self, action):
        return self.env.step(action)

    def render(self):
        return self.env.render()

    def close(self):
        self.env.close()

    def __getattr__(self, name):
        # Only reached when normal lookup fails: GridWorld's cell_of, mdp(), ... via unwrapped.
        if name.startswith("_") or name == "env":
            raise AttributeError(name)
        return getattr(self.env, name)


def make_gymnasium_env(tinyrl_id: str, **kwargs) -> GymnasiumEnv:
    """Gymnasium's entry point: the tinyrl env ``tinyrl_id`` (no time limit) in the adapter."""
    return GymnasiumEnv(registry[tinyrl_id].load()(**{**registry[tinyrl_id].kwargs, **kwargs}))


def register_gymnasium_envs() -> list:
    """Register every tinyrl id as ``tinyrl/<id>`` in gymnasium; returns the new ids."""
    added = []
    for env_id, env_spec in registry.items():
        if PREFIX + env_id in gymnasium.registry:
            continue
        gymnasium.register(
            id=PREFIX + env_id,
            entry_point=make_gymnasium_env,
            max_episode_steps=env_spec.max_episode_steps,
            reward_threshold=env_spec.reward_threshold,
            kwargs={"tinyrl_id": env_id},
        )
        added.append(PREFIX + env_id)
    return added
