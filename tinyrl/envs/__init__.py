"""Environments with Gymnasium's API: GridWorld (the lecture's 4x3 room), CartPole, wrappers.

>>> from tinyrl.envs import make
>>> env = make("GridWorld-v0", layout="4x3")
>>> obs, info = env.reset(seed=0)
>>> obs, reward, terminated, truncated, info = env.step(0)    # 0 = up

Registered ids: ``GridWorld-v0`` (kwargs of :class:`GridWorld`), ``CartPole-v1`` (500-step
limit, solved at 475), ``CartPole-v0`` (200 steps, solved at 195, as in the tutorial) and
``RaceTrack-v0`` (:class:`RaceTrack`, the racing thesis's car on ``track1``, 1000 steps).
Importing this package registers them in tinyrl's registry only; with gymnasium installed,
``import tinyrl.gym`` registers them in gymnasium's too, as ``tinyrl/<id>``.
"""

from tinyrl.envs import spaces
from tinyrl.envs.cartpole import CartPole
from tinyrl.envs.checker import EnvCheckError, check_env
from tinyrl.envs.core import Env, ResetNeeded, Wrapper
from tinyrl.envs.gridworld import GridWorld
from tinyrl.envs.observation_wrappers import (
    DiscretizeObservation,
    FrameDifference,
    FrameStack,
    TransformObservation,
)
from tinyrl.envs.racetrack import RaceTrack
from tinyrl.envs.registry import EnvSpec, make, register, registry, spec
from tinyrl.envs.spaces import Box, Discrete, MultiDiscrete
from tinyrl.envs.vector import AutoresetMode, SyncVectorEnv, VectorEnv
from tinyrl.envs.vector_cartpole import VectorCartPole
from tinyrl.envs.vector_racetrack import VectorRaceTrack
from tinyrl.envs.wrappers import ClipReward, RecordEpisodeStatistics, TimeLimit

register("GridWorld-v0", "tinyrl.envs.gridworld:GridWorld", kwargs={"layout": "4x3"})
register(
    "CartPole-v1", "tinyrl.envs.cartpole:CartPole", max_episode_steps=500, reward_threshold=475.0
)
register(
    "CartPole-v0", "tinyrl.envs.cartpole:CartPole", max_episode_steps=200, reward_threshold=195.0
)
register("RaceTrack-v0", "tinyrl.envs.racetrack:RaceTrack", max_episode_steps=1000)

__all__ = [
    "make",
    "register",
    "registry",
    "spec",
    "EnvSpec",
    "Env",
    "Wrapper",
    "ResetNeeded",
    "spaces",
    "Discrete",
    "Box",
    "MultiDiscrete",
    "GridWorld",
    "CartPole",
    "RaceTrack",
    "TimeLimit",
    "RecordEpisodeStatistics",
    "ClipReward",
    "TransformObservation",
    "DiscretizeObservation",
    "FrameStack",
    "FrameDifference",
    "VectorEnv",
    "SyncVectorEnv",
    "VectorCartPole",
    "VectorRaceTrack",
    "AutoresetMode",
    "check_env",
    "EnvCheckError",
]
