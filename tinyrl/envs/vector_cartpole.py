"""VectorCartPole: N CartPoles stepped by one set of NumPy operations on arrays of shape (N,).

Same physics as :class:`tinyrl.envs.CartPole` (its constants are read from that class) and
the same behaviour, random draws included, as Gymnasium's ``CartPoleVectorEnv``
(``gymnasium.make_vec("CartPole-v1", num_envs=N, vectorization_mode="vector_entry_point")``):
for the same seed and actions both return identical arrays. Autoreset mode NEXT_STEP
(see :mod:`tinyrl.envs.vector`); each copy is truncated after ``max_episode_steps``.

>>> envs = VectorCartPole(8)
>>> obs, info = envs.reset(seed=0)
>>> obs.shape, obs.dtype
((8, 4), dtype('float32'))
>>> obs, reward, terminated, truncated, info = envs.step(np.ones(8, dtype=np.int64))
>>> reward.shape, terminated.dtype
((8,), dtype('bool'))
"""

from __future__ import annotations

import numpy as np

from tinyrl._checks import check_choice, check_int
from tinyrl.envs.cartpole import CartPole, _reset_bounds
from tinyrl.envs.rendering import cartpole_frame
from tinyrl.envs.spaces import Discrete
from tinyrl.envs.vector import AutoresetMode, VectorEnv, batch_space, check_vector_actions

__all__ = ["VectorCartPole"]

C = CartPole  # the physical constants


class VectorCartPole(VectorEnv):
    """``num_envs`` CartPoles in one array each for x, x_dot, theta, theta_dot.

    Parameters
    ----------
    num_envs : int
        Number of copies, >= 1.
    max_episode_steps : int, default 500
        Truncation limit of each copy (CartPole-v1's).
    sutton_barto_reward : bool, default False
        0 per step and -1 at termination instead of +1 per step.
    render_mode : {None, "rgb_array"}
        ``render()`` then returns a tuple of (400, 600, 3) frames.

    Attributes
    ----------
    state : ndarray of shape (4, num_envs), float64
        Rows x, x_dot, theta, theta_dot (Gymnasium's layout).
    """

    metadata = {
        "render_modes": ["rgb_array"],
        "render_fps": 50,
        "autoreset_mode": AutoresetMode.NEXT_STEP,
    }

    def __init__(
        self,
        num_envs: int = 1,
        *,
        max_episode_steps: int = 500,
        sutton_barto_reward: bool = False,
        render_mode=None,
    ):
        self.num_envs = check_int("num_envs", num_envs, low=1)
        self.max_episode_steps = check_int("max_episode_steps", max_episode_steps, low=1)
        self.render_mode = check_choice("render_mode", render_mode, [None, "rgb_array"])
        self.sutton_barto_reward = bool(sutton_barto_reward)
        single = CartPole()
        self.single_observation_space, self.single_action_space = (
            single.observation_space,
            Discrete(2),
        )
        self.observation_space = batch_space(single.observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self._force = np.array([-C.force_mag, C.force_mag])  # indexed by the action
        self.state = None
        self.low, self.high = -0.05, 0.05

    def reset(self, *, seed=None, options=None):
        self._seed(seed)
        self.low, self.high = _reset_bounds(options, -0.05, 0.05)
        self.state = self.np_random.uniform(self.low, self.high, size=(4, self.num_envs))  # (4, N)
        self.steps = np.zeros(self.num_envs, dtype=np.int32)
        self.prev_done = np.zeros(self.num_envs, dtype=bool)
        return self.state.T.astype(np.float32), {}

    def step(self, actions):
        if self.state is None:
            raise ValueError("VectorCartPole.step: call reset() before step()")
        actions = check_vector_actions(actions, self.num_envs, 2, allow_bool=True)
        state = self.state  # (4, N), updated in place
        x, x_dot, theta, theta_dot = state  # views, (N,) each
        force = self._force[actions]  # (N,)
        costheta, sintheta = np.cos(theta), np.sin(theta)
        # The equations of CartPole.step, computed in place to save temporaries, with each
        # product and sum in Gymnasium's order so that the floats agree bit for bit:
        # temp = (F + m_p l theta_dot^2 sin) / (m_c + m_p)
        temp = np.square(theta_dot)
        temp *= C.polemass_length
        temp *= sintheta
        temp += force
        temp /= C.total_mass
        # thetaacc = (g sin - cos temp) / (l (4/3 - m_p cos^2 / (m_c + m_p)))
        thetaacc = sintheta * C.gravity
        thetaacc -= costheta * temp
        denominator = np.square(costheta)
        denominator *= C.masspole
        denominator /= C.total_mass
        np.subtract(4.0 / 3.0, denominator, out=denominator)
        denominator *= C.length
        thetaacc /= denominator
        # xacc = temp - m_p l thetaacc cos / (m_c + m_p)
        xacc = thetaacc * C.polemass_length
        xacc *= costheta
        xacc /= C.total_mass
        np.subtract(temp, xacc, out=xacc)
        # Explicit Euler: x and theta move with the old velocities (updated after them).
        x += C.tau * x_dot
        x_dot += C.tau * xacc
        theta += C.tau * theta_dot
        theta_dot += C.tau * thetaacc
        terminated = (np.abs(x) > C.x_threshold) | (np.abs(theta) > C.theta_threshold_radians)
        self.steps += 1
        truncated = self.steps >= self.max_episode_steps
        if self.sutton_barto_reward:
            reward = -terminated.astype(np.float32)
        else:
            reward = np.ones(self.num_envs, dtype=np.float32)
        done = self.prev_done
        if done.any():  # NEXT_STEP autoreset of the copies done last step
            state[:, done] = self.np_random.uniform(self.low, self.high, size=(4, int(done.sum())))
            self.steps[done] = 0
            reward[done] = 0.0
            terminated[done] = False
            truncated[done] = False
        self.prev_done = terminated | truncated
        return state.T.astype(np.float32), reward, terminated, truncated, {}

    def render(self):
        """A tuple of (400, 600, 3) uint8 frames, one per copy (None without render_mode)."""
        if self.render_mode is None:
            return None
        if self.state is None:
            raise ValueError("VectorCartPole.render: call reset() before render()")
        return tuple(
            cartpole_frame(x, theta, x_threshold=C.x_threshold, pole_half_length=C.length)
            for x, theta in zip(self.state[0], self.state[2])
        )
