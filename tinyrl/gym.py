"""The Gymnasium plugin: importing this module registers every tinyrl env in gymnasium.

Gymnasium's own plugins register their envs when their package is imported (``import
ale_py``, ``import highway_env``); tinyrl keeps that step out of ``import tinyrl`` (which
changes nothing outside tinyrl) and puts it here. With gymnasium installed (extra ``gym``)::

    import gymnasium
    import tinyrl.gym

    gymnasium.register_envs(tinyrl.gym)        # a no-op that shows linters the import is used
    env = gymnasium.make("tinyrl/CartPole-v1")

or, without importing anything first, ``gymnasium.make("tinyrl.gym:tinyrl/CartPole-v1")``
(gymnasium imports the module before the ``:``).

>>> import gymnasium
>>> env = gymnasium.make("tinyrl/GridWorld-v0", layout="cliff")
>>> env.unwrapped.mdp().n_states                  # tinyrl's methods, through the adapter
38
>>> gymnasium.make("tinyrl/CartPole-v1").spec.max_episode_steps
500

Each id keeps its time limit and reward threshold (``tinyrl/CartPole-v1``: solved at 475).
An env registered with :func:`tinyrl.envs.register` after this import is added by calling
:func:`register_gymnasium_envs` again. The adapter itself is
:class:`tinyrl.envs.interop.GymnasiumEnv`.
"""

from tinyrl.envs.interop import (
    GymnasiumEnv,
    make_gymnasium_env,
    register_gymnasium_envs,
    to_gymnasium_space,
)

__all__ = ["GymnasiumEnv", "make_gymnasium_env", "register_gymnasium_envs", "to_gymnasium_space"]

register_gymnasium_envs()  # the plugin's one job; idempotent
