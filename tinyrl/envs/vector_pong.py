"""VectorPong: N games of :class:`tinyrl.envs.Pong` stepped as one NumPy batch.

Copy i plays the same games as ``Pong`` reset with ``seed + i`` and then reset without a
seed at each game's end (its own generator, as ``SyncVectorEnv`` would): the two share
:class:`tinyrl.envs.pong_core.PongCore`. Autoreset mode SAME_STEP: on the step where copy i
ends, ``obs[i]`` is the first frame of its next game and ``info["final_obs"][i]`` the last
of the one that ended (mask ``info["_final_obs"]``), as Gymnasium's ``SyncVectorEnv(...,
autoreset_mode=SAME_STEP)``. ``frame_difference=True`` returns ``frame_t - frame_{t-1}``
(zeros on a game's first step), as :class:`tinyrl.envs.FrameDifference` on each copy.

>>> envs = VectorPong(4, frame_shape=(40, 40), frame_difference=True)
>>> obs, info = envs.reset(seed=0)
>>> obs.shape, float(abs(obs).max())
((4, 40, 40), 0.0)
>>> obs, reward, terminated, truncated, info = envs.step(np.array([0, 1, 2, 1]))
>>> reward.shape, terminated.dtype
((4,), dtype('bool'))
"""

from __future__ import annotations

import numpy as np

from tinyrl._checks import check_bool, check_choice, check_int, check_number
from tinyrl.envs.pong import OPPONENT_SPEED, check_frame_shape, pong_rgb
from tinyrl.envs.pong_core import PongCore
from tinyrl.envs.spaces import Box, Discrete
from tinyrl.envs.vector import AutoresetMode, VectorEnv, batch_space, check_vector_actions

__all__ = ["VectorPong"]


class VectorPong(VectorEnv):
    """``num_envs`` Pong games in one set of arrays.

    Parameters
    ----------
    num_envs : int
    frame_shape : (int, int), default (80, 80)
    points_to_win : int, default 21
    opponent_speed : float, default 0.02
    max_episode_steps : int, default 20_000
        Each copy is truncated after this many steps (``make("Pong-v0")``'s limit).
    frame_difference : bool, default False
        Observe frame differences (float32 in {-1, 0, 1}) instead of frames.
    render_mode : {None, "rgb_array"}
        ``render()`` returns a tuple of colour frames, one per copy.

    Attributes
    ----------
    core : PongCore
        The state arrays; ``core.score`` is (num_envs, 2): agent's points, opponent's.
    """

    metadata = {
        "render_modes": ["rgb_array"],
        "render_fps": 30,
        "autoreset_mode": AutoresetMode.SAME_STEP,
    }

    def __init__(
        self,
        num_envs: int = 1,
        *,
        frame_shape=(80, 80),
        points_to_win: int = 21,
        opponent_speed: float = OPPONENT_SPEED,
        max_episode_steps: int = 20_000,
        frame_difference: bool = False,
        render_mode=None,
    ):
        self.num_envs = check_int("num_envs", num_envs, low=1)
        self.frame_shape = check_frame_shape(frame_shape)
        self.points_to_win = check_int("points_to_win", points_to_win, low=1)
        self.opponent_speed = check_number("opponent_speed", opponent_speed, low=0)
        self.max_episode_steps = check_int("max_episode_steps", max_episode_steps, low=1)
        self.frame_difference = check_bool("frame_difference", frame_difference)
        self.render_mode = check_choice("render_mode", render_mode, [None, "rgb_array"])
        self.core = PongCore(self.num_envs, self.frame_shape, self.points_to_win, opponent_speed)
        low = -1.0 if self.frame_difference else 0.0
        self.single_observation_space = Box(low, 1.0, shape=self.frame_shape, dtype=np.float32)
        self.single_action_space = Discrete(3)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.steps = None
        self._frames = None  # (N, H, W), the last frames drawn

    def reset(self, *, seed=None, options=None):
        """Start every copy; copy i is seeded with ``seed + i`` (fresh entropy if None)."""
        seed = check_int("seed", seed, low=0, allow_none=True)
        for i in range(self.num_envs):
            self.core.rngs[i] = np.random.default_rng(None if seed is None else seed + i)
        everyone = np.arange(self.num_envs)
        self.core.new_game(everyone)
        self.steps = np.zeros(self.num_envs, dtype=np.int64)
        self._frames = self.core.draw(np.empty((self.num_envs, *self.frame_shape), np.float32))
        obs = np.zeros_like(self._frames) if self.frame_difference else self._frames.copy()
        return obs, {}

    def step(self, actions):
        if self.steps is None:
            raise ValueError("VectorPong.step: call reset() before step()")
        actions = check_vector_actions(actions, self.num_envs, 3)
        rewards = self.core.step(actions.astype(np.int64))  # (N,)
        self.steps += 1
        terminated = self.core.won()
        truncated = (self.steps >= self.max_episode_steps) & ~terminated
        frames = self.core.draw(np.empty_like(self._frames))  # (N, H, W)
        obs = frames - self._frames if self.frame_difference else frames
        self._frames = frames
        info = {}
        done = np.flatnonzero(terminated | truncated)
        if done.size:  # SAME_STEP autoreset
            final = np.empty(self.num_envs, dtype=object)
            for i in done:
                final[i] = obs[i].copy()
            info = {"final_obs": final, "_final_obs": terminated | truncated}
            self.core.new_game(done)
            self.steps[done] = 0
            self._frames = self.core.draw(np.empty_like(frames))
            obs = obs.copy()
            obs[done] = 0.0 if self.frame_difference else self._frames[done]
        return obs, rewards, terminated, truncated, info

    def render(self):
        """A tuple of (4H, 4W, 3) uint8 frames, one per copy (None without render_mode)."""
        if self.render_mode is None:
            return None
        if self._frames is None:
            raise ValueError("VectorPong.render: call reset() before render()")
        return tuple(pong_rgb(frame) for frame in self._frames)
