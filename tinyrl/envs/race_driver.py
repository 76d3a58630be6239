"""A scripted driver: pure pursuit of a line along the road that goes round the obstacles.

It knows the track and the car's pose (privileged information no learned driver gets), so
it serves as a sanity check that laps can be driven, as the stand-in for the thesis's human
player, and as the expert that records demonstrations.

The line is the centre line shifted by ``o(s)`` to the left, where each obstacle at
arclength s_j on side +-1 pushes it ``1.3`` to the other side with a raised-cosine bump of
half width 14. Each step the driver aims at the line point ``lookahead`` ahead of the
nearest one (pure pursuit: curvature ``kappa = 2 sin(alpha) / L`` towards it, for the angle
alpha between the heading and the aim) and slows where the road ahead bends so that
``v <= 0.8 * omega_max * R`` for the tightest radius R in the next 12 of road.

>>> from tinyrl.envs import RaceTrack
>>> env = RaceTrack(track="track1")
>>> obs, info = env.reset(seed=0)
>>> driver = CentreLineDriver()
>>> action = driver.act_env(env)
>>> action.shape, bool(abs(action[0]) <= 1)
((2,), True)
"""

from __future__ import annotations

import math

import numpy as np

from tinyrl._checks import check_number
from tinyrl.envs.race_cars import MAX_SPEED, MAX_TURN_RATE_DEG
from tinyrl.envs.tracks import turning_angles

__all__ = ["CentreLineDriver", "driving_line"]


def driving_line(track, *, shift=1.3, half_width=14.0):
    """The line the driver follows: ``(points (P, 2), radius of curvature (P,))``."""
    s = track.arclength  # (P,)
    offset = np.zeros_like(s)
    for s_j, side in zip(track.obstacle_s, track.obstacle_side):
        gap = (s - s_j + track.length / 2) % track.length - track.length / 2  # signed, wrapped
        bump = np.where(np.abs(gap) < half_width, 0.5 * (1 + np.cos(np.pi * gap / half_width)), 0)
        offset -= side * shift * bump
    points = track.points + offset[:, None] * track.normals  # (P, 2)
    steps = np.hypot(*(np.roll(points, -1, axis=0) - points).T)
    radius = steps / np.maximum(turning_angles(points), 1e-9)  # (P,)
    return points, radius


class CentreLineDriver:
    """Drive along :func:`driving_line` with pure pursuit.

    Parameters
    ----------
    lookahead : float, default 5.0
        Distance along the line to the aim point.
    max_throttle : float, default 1.0
        Throttle on straights (lower it to drive a slower expert).
    """

    def __init__(self, *, lookahead=5.0, max_throttle=1.0):
        self.lookahead = check_number("lookahead", lookahead, low=1.0)
        self.max_throttle = check_number("max_throttle", max_throttle, low=0.05, high=1.0)
        self._lines = {}

    def act_pose(self, track, x, y, heading):
        """``[throttle, steering]`` (float64 (2,)) for a car at (x, y) heading ``heading``."""
        if id(track) not in self._lines:
            self._lines[id(track)] = driving_line(track)
        points, radius = self._lines[id(track)]
        n = len(points)
        nearest = int(np.argmin((points[:, 0] - x) ** 2 + (points[:, 1] - y) ** 2))
        step = track.length / n
        aim = points[(nearest + int(round(self.lookahead / step))) % n]
        alpha = math.atan2(aim[1] - y, aim[0] - x) - heading
        alpha = (alpha + math.pi) % (2 * math.pi) - math.pi
        window = radius[(nearest + np.arange(int(12 / step))) % n]
        omega_max = math.radians(MAX_TURN_RATE_DEG)
        speed = min(self.max_throttle * MAX_SPEED, 0.8 * omega_max * float(window.min()))
        speed = max(speed, 2.0)
        kappa = 2 * math.sin(alpha) / self.lookahead  # pure pursuit curvature
        steer = float(np.clip(-speed * kappa / omega_max, -1.0, 1.0))  # + steer turns right
        return np.array([speed / MAX_SPEED, steer])

    def act_env(self, env, car=0):
        """The action for car ``car`` of a RaceTrack or VectorRaceTrack (read from its state)."""
        env = env.unwrapped
        cars = env.cars
        return self.act_pose(
            cars.tracks[int(cars.track_id[car])], cars.x[car], cars.y[car], cars.heading[car]
        )
