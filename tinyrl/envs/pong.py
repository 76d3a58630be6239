"""Pong from pixels: the game of the lecture's policy-gradient talk, drawn in NumPy.

The agent moves the right paddle, a tracking opponent the left one; the observation is the
grey frame, the input of the talk's network is the difference of two frames
(:class:`tinyrl.envs.FrameDifference`). The rules are in :mod:`tinyrl.envs.pong_core`.

>>> env = Pong(frame_shape=(40, 40))
>>> obs, info = env.reset(seed=0)
>>> obs.shape, obs.dtype, float(obs.max())
((40, 40), dtype('float32'), 1.0)
>>> obs, reward, terminated, truncated, info = env.step(0)      # 0 = up
>>> reward, terminated, info["score"]
(0.0, False, (0, 0))
"""

from __future__ import annotations

import numpy as np

from tinyrl._checks import check_int, check_number, fail
from tinyrl.envs.core import Env, ResetNeeded
from tinyrl.envs.pong_core import PongCore
from tinyrl.envs.spaces import Box, Discrete

__all__ = ["Pong", "pong_rgb", "check_frame_shape"]

UP, STAY, DOWN = 0, 1, 2
OPPONENT_SPEED = 0.02  # v_o: half the agent's paddle speed, below the steep ball's 0.045


def check_frame_shape(frame_shape) -> tuple[int, int]:
    """``frame_shape`` as a tuple (H, W) of ints >= 16, or a ValueError naming it."""
    if not isinstance(frame_shape, (tuple, list)) or len(frame_shape) != 2:
        fail("frame_shape", "a pair (height, width) of ints >= 16", frame_shape)
    return tuple(check_int(f"frame_shape[{i}]", s, low=16) for i, s in enumerate(frame_shape))


def pong_rgb(frame, *, scale=4) -> np.ndarray:
    """A colour image of a grey Pong frame: opponent brown, agent green, ball white.

    Parameters
    ----------
    frame : ndarray of shape (H, W)
        1 where something is drawn (a frame of :class:`Pong`).
    scale : int
        Each pixel becomes a ``scale`` x ``scale`` block.

    Returns
    -------
    ndarray of shape (H * scale, W * scale, 3), uint8
    """
    frame = np.asarray(frame) > 0  # (H, W)
    H, W = frame.shape
    image = np.empty((H, W, 3), dtype=np.uint8)
    image[:] = (144, 72, 17)  # Atari Pong's court colour
    image[frame] = (236, 236, 236)
    side = np.arange(W) < W // 10  # (W,), the opponent's columns
    image[frame & side[None, :]] = (213, 130, 74)
    image[frame & (np.arange(W) >= W - W // 10)[None, :]] = (92, 186, 92)
    return np.repeat(np.repeat(image, scale, axis=0), scale, axis=1)


class Pong(Env):
    """Two paddles and a ball; the agent plays right against an opponent that tracks the ball.

    ## Action Space
    ``Discrete(3)``: 0 moves the paddle up, 1 keeps it still, 2 moves it down (0.04 of the
    court's height per step).

    ## Observation Space
    ``Box(0, 1, (H, W), float32)``, default (80, 80): the grey frame, 1 on the paddles and
    the ball, 0 elsewhere (the 80x80 frame everyone preprocesses Atari Pong to). The court
    does not depend on the frame size: ``frame_shape=(40, 40)`` draws the same game coarser.

    ## Rewards
    +1 when the ball passes the opponent, -1 when it passes the agent, else 0.

    ## Starting State
    Paddles centred, score 0-0; each point starts with the ball on the centre line at a
    uniform height in (0.25, 0.75), heading to a random side with a uniform vertical speed
    in (-0.0225, 0.0225), drawn from ``np_random``.

    ## Episode End
    Terminated when a side reaches ``points_to_win`` (21). ``make("Pong-v0")`` also
    truncates at 20,000 steps. ``info["score"]`` is (agent's points, opponent's points).

    Parameters
    ----------
    frame_shape : (int, int), default (80, 80)
    points_to_win : int, default 21
    opponent_speed : float, default 0.02
        The opponent paddle's top speed; the ball's steepest vertical speed is 0.045, so a
        shot off a paddle's end can outrun it.
    render_mode : {None, "rgb_array"}
        ``render()`` returns the frame in colour, (4H, 4W, 3) uint8.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(
        self,
        *,
        frame_shape=(80, 80),
        points_to_win: int = 21,
        opponent_speed: float = OPPONENT_SPEED,
        render_mode=None,
    ):
        self._check_render_mode(render_mode)
        self.frame_shape = check_frame_shape(frame_shape)
        self.points_to_win = check_int("points_to_win", points_to_win, low=1)
        self.opponent_speed = check_number("opponent_speed", opponent_speed, low=0)
        self.core = PongCore(1, self.frame_shape, self.points_to_win, self.opponent_speed)
        self.observation_space = Box(0.0, 1.0, shape=self.frame_shape, dtype=np.float32)
        self.action_space = Discrete(3)
        self._frame = np.zeros((1, *self.frame_shape), dtype=np.float32)  # (1, H, W)
        self._done = True
        self._started = False

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.core.rngs[0] = self.np_random
        self.core.new_game(np.array([0]))
        self._done, self._started = False, True
        return self.core.draw(self._frame)[0].copy(), {"score": (0, 0)}

    def step(self, action):
        if type(action) is not int and not self.action_space.contains(action):
            self._refuse_action(action)
        if action not in (UP, STAY, DOWN):
            self._refuse_action(action)
        if self._done:
            raise ResetNeeded(
                "Pong.step: the game has ended (or reset() was never called); "
                "call reset() before step()"
            )
        reward = float(self.core.step(np.array([int(action)]))[0])
        terminated = bool(self.core.won()[0])
        self._done = terminated
        score = tuple(int(s) for s in self.core.score[0])
        return self.core.draw(self._frame)[0].copy(), reward, terminated, False, {"score": score}

    def render(self):
        if self.render_mode is None:
            return None
        if not self._started:
            raise ResetNeeded("Pong.render: call reset() before render()")
        return pong_rgb(self._frame[0])
