"""Wrappers that change episodes and rewards: TimeLimit, RecordEpisodeStatistics, ClipReward.

Each behaves like the Gymnasium 1.x wrapper of the same name. Wrappers that change the
observation are in :mod:`tinyrl.envs.observation_wrappers`.

>>> from tinyrl.envs import make
>>> env = RecordEpisodeStatistics(make("CartPole-v1"))
>>> obs, info = env.reset(seed=0)
>>> done = False
>>> while not done:
...     obs, reward, terminated, truncated, info = env.step(1)   # always push right
...     done = terminated or truncated
>>> info["episode"]["r"], info["episode"]["l"]
(8.0, 8)
"""

from __future__ import annotations

import time
from collections import deque

from tinyrl._checks import check_int, check_number
from tinyrl.envs.core import ResetNeeded, Wrapper

__all__ = ["TimeLimit", "RecordEpisodeStatistics", "ClipReward"]


class TimeLimit(Wrapper):
    """Truncate episodes after ``max_episode_steps`` steps (``truncated=True``).

    Parameters
    ----------
    env : Env
        The environment.
    max_episode_steps : int
        Steps per episode; the step that reaches it returns ``truncated=True``.
    """

    def __init__(self, env, max_episode_steps: int):
        super().__init__(env)
        self.max_episode_steps = check_int("max_episode_steps", max_episode_steps, low=1)
        self._elapsed_steps = None  # None until the first reset

    def reset(self, *, seed=None, options=None):
        self._elapsed_steps = 0
        return self.env.reset(seed=seed, options=options)

    def step(self, action):
        if self._elapsed_steps is None:
            raise ResetNeeded("TimeLimit.step: call reset() before step()")
        if self._elapsed_steps >= self.max_episode_steps:
            raise ResetNeeded(
                f"TimeLimit.step: the episode was truncated after "
                f"{self.max_episode_steps} steps; call reset() to start a new one"
            )
        obs, reward, terminated, truncated, info = self.env.step(action)
        self._elapsed_steps += 1
        if self._elapsed_steps >= self.max_episode_steps:
            truncated = True
        return obs, reward, terminated, truncated, info


class RecordEpisodeStatistics(Wrapper):
    """At each episode's end, ``info["episode"] = {"r": return, "l": length, "t": seconds}``.

    Parameters
    ----------
    env : Env
        The environment.
    buffer_length : int, default 100
        How many recent episodes ``return_queue``, ``length_queue`` and ``time_queue`` keep.

    Attributes
    ----------
    return_queue, length_queue, time_queue : collections.deque
        Undiscounted returns, lengths and wall-clock durations of the recent episodes.
    episode_count : int
        Episodes finished so far.
    """

    def __init__(self, env, buffer_length: int = 100):
        super().__init__(env)
        buffer_length = check_int("buffer_length", buffer_length, low=1)
        self.return_queue = deque(maxlen=buffer_length)
        self.length_queue = deque(maxlen=buffer_length)
        self.time_queue = deque(maxlen=buffer_length)
        self.episode_count = 0
        self._return, self._length, self._start = 0.0, 0, time.perf_counter()

    def reset(self, *, seed=None, options=None):
        self._return, self._length, self._start = 0.0, 0, time.perf_counter()
        return self.env.reset(seed=seed, options=options)

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        self._return += float(reward)
        self._length += 1
        if terminated or truncated:
            elapsed = round(time.perf_counter() - self._start, 6)
            info = {**info, "episode": {"r": self._return, "l": self._length, "t": elapsed}}
            self.return_queue.append(self._return)
            self.length_queue.append(self._length)
            self.time_queue.append(elapsed)
            self.episode_count += 1
        return obs, reward, terminated, truncated, info


class ClipReward(Wrapper):
    """Clip each reward to ``[min_reward, max_reward]`` (DQN's reward clipping to [-1, 1]).

    Parameters
    ----------
    env : Env
        The environment.
    min_reward, max_reward : float
        Bounds; ``min_reward <= max_reward``.
    """

    def __init__(self, env, min_reward: float = -1.0, max_reward: float = 1.0):
        super().__init__(env)
        self.min_reward = check_number("min_reward", min_reward)
        self.max_reward = check_number("max_reward", max_reward, low=self.min_reward)

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        return (
            obs,
            min(max(float(reward), self.min_reward), self.max_reward),
            terminated,
            truncated,
            info,
        )
