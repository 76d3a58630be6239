"""The real Atari Pong (Gymnasium's ``ALE/Pong-v5``) with tinyrl Pong's frames and moves.

Needs ``ale-py``, which ships the game (``pip install ".[atari]"`` from a clone). The
wrapper does Karpathy's preprocessing, so the agent that plays :class:`tinyrl.envs.Pong`
plays Atari:

    210x160x3 RGB  ->  crop rows 35..194 (the score and borders go)  ->  every 2nd pixel
    of the red channel (80x80)  ->  0 for the two background colours, 1 for the rest

and a ``frame_shape`` of (80 / k, 80 / k) keeps every k-th of those pixels. Moves 0, 1, 2
(up, stay, down) are the ALE actions RIGHT, NOOP and LEFT (the agent's paddle is the green
one on the right, as in tinyrl's Pong).

>>> env = make_atari_pong(frame_shape=(40, 40))       # doctest: +SKIP
>>> env.reset(seed=0)[0].shape                        # doctest: +SKIP
(40, 40)
"""

from __future__ import annotations

import numpy as np

from tinyrl._checks import fail
from tinyrl.envs.core import Wrapper
from tinyrl.envs.pong import DOWN, STAY, UP, check_frame_shape
from tinyrl.envs.spaces import Box, Discrete

__all__ = ["AtariPongFrames", "preprocess_atari_frame", "make_atari_pong"]

BACKGROUND = (144, 109)  # red channel of Atari Pong's two background colours
ALE_ACTIONS = {UP: 2, STAY: 0, DOWN: 3}  # RIGHT moves the paddle up, LEFT down


def preprocess_atari_frame(frame, frame_shape=(80, 80)) -> np.ndarray:
    """One 210x160x3 uint8 Atari Pong frame as a grey (H, W) float32 frame in {0, 1}.

    Parameters
    ----------
    frame : ndarray of shape (210, 160, 3), uint8
    frame_shape : (int, int)
        (80, 80), or (80 / k, 80 / k) for an integer k.
    """
    frame = np.asarray(frame)
    if frame.shape != (210, 160, 3):
        fail("frame", "an Atari frame of shape (210, 160, 3)", f"shape {frame.shape}")
    H, W = frame_shape
    red = frame[35 : 195 : 160 // H, :: 160 // W, 0]  # (H, W)
    out = np.ones(red.shape, dtype=np.float32)
    out[(red == BACKGROUND[0]) | (red == BACKGROUND[1])] = 0.0
    return out


class AtariPongFrames(Wrapper):
    """Observe preprocessed grey frames and take tinyrl Pong's moves on ``ALE/Pong-v5``.

    Parameters
    ----------
    env : a Gymnasium ``ALE/Pong-v5`` env (RGB observations)
    frame_shape : (int, int), default (80, 80)
        (80, 80), (40, 40), (20, 20) or (16, 16).
    """

    def __init__(self, env, *, frame_shape=(80, 80)):
        super().__init__(env)
        self.frame_shape = check_frame_shape(frame_shape)
        if self.frame_shape[0] != self.frame_shape[1] or 80 % self.frame_shape[0]:
            fail("frame_shape", "(80 / k, 80 / k) for an integer k", frame_shape)
        self.observation_space = Box(0.0, 1.0, shape=self.frame_shape, dtype=np.float32)
        self.action_space = Discrete(3)

    def reset(self, *, seed=None, options=None):
        obs, info = self.env.reset(seed=seed, options=options)
        return preprocess_atari_frame(obs, self.frame_shape), info

    def step(self, action):
        if action not in ALE_ACTIONS:
            self._refuse_action(action)
        obs, reward, terminated, truncated, info = self.env.step(ALE_ACTIONS[int(action)])
        return preprocess_atari_frame(obs, self.frame_shape), reward, terminated, truncated, info


def make_atari_pong(*, frame_shape=(80, 80), **kwargs):
    """``AtariPongFrames(gymnasium.make("ALE/Pong-v5", **kwargs))``; needs ale-py."""
    try:
        import ale_py
        import gymnasium
    except ImportError as error:
        raise ImportError(
            "make_atari_pong needs gymnasium and ale-py (which ships the Atari ROMs): "
            'pip install ".[atari]" from a clone'
        ) from error
    gymnasium.register_envs(ale_py)
    return AtariPongFrames(gymnasium.make("ALE/Pong-v5", **kwargs), frame_shape=frame_shape)
