"""CartPole: balance a pole on a cart (Barto, Sutton and Anderson 1983), as Gymnasium's CartPole-v1.

Same constants, equations of motion, Euler integrator, thresholds, reward and seeding as
``gymnasium.envs.classic_control.CartPoleEnv``: for the same seed and actions the two
return the same observations, rewards and termination step (``tests/envs`` checks this).

>>> env = CartPole()
>>> obs, info = env.reset(seed=42)
>>> obs.shape, obs.dtype
((4,), dtype('float32'))
>>> obs, reward, terminated, truncated, info = env.step(1)
>>> reward, terminated, truncated
(1.0, False, False)
"""

from __future__ import annotations

import math

import numpy as np

from tinyrl._checks import check_number
from tinyrl.envs.core import Env, ResetNeeded
from tinyrl.envs.rendering import cartpole_frame
from tinyrl.envs.spaces import Box, Discrete

__all__ = ["CartPole"]


class CartPole(Env):
    """A pole hinged on a cart that moves on a frictionless track.

    ## Action Space
    ``Discrete(2)``: 0 pushes the cart left, 1 pushes it right, with a force of 10 N.

    ## Observation Space
    ``Box`` of shape (4,), float32: cart position x (m), cart velocity (m/s), pole angle
    theta (rad, 0 = upright), pole angular velocity (rad/s). Bounds: x in [-4.8, 4.8],
    theta in [-0.418, 0.418] (twice the termination thresholds), velocities unbounded.

    ## Rewards
    +1 for every step, including the step that ends the episode (Gymnasium's default);
    with ``sutton_barto_reward=True``, 0 per step and -1 on the terminating step.

    ## Starting State
    All four state variables uniform in (-0.05, 0.05), drawn as
    ``np_random.uniform(-0.05, 0.05, size=4)`` like Gymnasium; ``options={"low": l,
    "high": h}`` in ``reset`` changes the interval.

    ## Episode End
    Terminated when ``|theta| > 12`` degrees or ``|x| > 2.4``. Truncation after 500 steps is added
    by ``make("CartPole-v1")`` (``TimeLimit``); the task counts as solved at an average
    return of 475. Stepping a finished episode raises :class:`ResetNeeded`.

    Parameters
    ----------
    sutton_barto_reward : bool, default False
        Use the original 0 / -1 reward.
    render_mode : {None, "rgb_array"}
        ``"rgb_array"``: ``render()`` returns a (400, 600, 3) uint8 image drawn in NumPy.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 50}

    # Physical constants (Gymnasium's CartPoleEnv)
    gravity = 9.8
    masscart = 1.0
    masspole = 0.1
    total_mass = masspole + masscart
    length = 0.5  # half the pole's length
    polemass_length = masspole * length
    force_mag = 10.0
    tau = 0.02  # seconds between state updates
    theta_threshold_radians = 12 * 2 * math.pi / 360
    x_threshold = 2.4

    def __init__(self, *, sutton_barto_reward: bool = False, render_mode=None):
        self._check_render_mode(render_mode)
        self.sutton_barto_reward = bool(sutton_barto_reward)
        high = np.array(
            [self.x_threshold * 2, np.inf, self.theta_threshold_radians * 2, np.inf],
            dtype=np.float32,
        )
        self.action_space = Discrete(2)
        self.observation_space = Box(-high, high, dtype=np.float32)
        self.state = None  # (x, x_dot, theta, theta_dot), float64
        self._done = True

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        low, high = _reset_bounds(options, -0.05, 0.05)
        self.state = self.np_random.uniform(low=low, high=high, size=(4,))  # (4,) float64
        self._done = False
        return np.array(self.state, dtype=np.float32), {}

    def step(self, action):
        if type(action) is not int and not self.action_space.contains(action):
            self._refuse_action(action)
        if action == 1:
            force = self.force_mag
        elif action == 0:
            force = -self.force_mag
        else:
            self._refuse_action(action)
        if self._done:
            raise ResetNeeded(
                "CartPole.step: the episode has ended (or reset() was never "
                "called); call reset() before step()"
            )
        x, x_dot, theta, theta_dot = self.state.tolist()
        costheta, sintheta = math.cos(theta), math.sin(theta)
        # Equations of motion (Florian 2007, eqs. 23-24, the frictionless case); the
        # operations are in Gymnasium's order so that the floats agree bit for bit.
        temp = (force + self.polemass_length * (theta_dot * theta_dot) * sintheta) / self.total_mass
        thetaacc = (self.gravity * sintheta - costheta * temp) / (
            self.length * (4.0 / 3.0 - self.masspole * (costheta * costheta) / self.total_mass)
        )
        xacc = temp - self.polemass_length * thetaacc * costheta / self.total_mass
        # Explicit Euler step: positions use the old velocities.
        x = x + self.tau * x_dot
        x_dot = x_dot + self.tau * xacc
        theta = theta + self.tau * theta_dot
        theta_dot = theta_dot + self.tau * thetaacc
        self.state = np.array((x, x_dot, theta, theta_dot))
        terminated = (
            x < -self.x_threshold
            or x > self.x_threshold
            or theta < -self.theta_threshold_radians
            or theta > self.theta_threshold_radians
        )
        self._done = terminated
        if self.sutton_barto_reward:
            reward = -1.0 if terminated else 0.0
        else:
            reward = 1.0
        return np.array(self.state, dtype=np.float32), reward, terminated, False, {}

    def render(self):
        if self.render_mode is None:
            return None
        if self.state is None:
            raise ResetNeeded("CartPole.render: call reset() before render()")
        return cartpole_frame(
            self.state[0], self.state[2], x_threshold=self.x_threshold, pole_half_length=self.length
        )


def _reset_bounds(options, default_low, default_high):
    """``(low, high)`` from reset ``options`` (Gymnasium's ``maybe_parse_reset_bounds``)."""
    if options is None:
        return default_low, default_high
    low = check_number("options['low']", options.get("low", default_low))
    high = check_number("options['high']", options.get("high", default_high), low=low)
    return low, high
