"""The racing thesis's three metrics of a driver (chapter 4), over 7 laps of a track.

1. **Lap time**: seconds from crossing the start line to crossing it again (steps x 0.1 s).
2. **Throttle shares**: the share of each lap spent at full (0.9 < throttle <= 1), medium
   (0.5 < throttle <= 0.9) and low (0.1 < throttle <= 0.5) throttle, the thesis's three
   timers; the rest of the lap (throttle <= 0.1: coasting, braking, reversing) is ``other``.
3. **Crashes per lap**: as in the thesis's evaluation, a crash does not end the race: the
   car restarts at the last checkpoint it passed and the lap's clock keeps running.

A driver is an agent (its greedy ``act(obs, explore=False)``), a function obs -> action, or
an object with ``act_env(env)`` that reads the car's state (the scripted
:class:`tinyrl.envs.race_driver.CentreLineDriver`, the stand-in for the thesis's human).

>>> from tinyrl.envs.race_driver import CentreLineDriver
>>> result = race_metrics(CentreLineDriver(), "track1", laps=2)
>>> result.completed, round(float(result.lap_times.mean()), 1), result.crashes.tolist()
(2, 19.8, [0, 0])
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tinyrl._checks import check_int, fail
from tinyrl.agents.training import as_policy
from tinyrl.envs.race_cars import DT, KINDS
from tinyrl.envs.racetrack import RaceTrack, resolve_tracks

__all__ = ["RaceMetrics", "throttle_bins", "driver_policy", "race_metrics", "race_table"]

BINS = ("full", "medium", "low", "other")


def throttle_bins(throttle):
    """Bin of each throttle: 0 full (0.9, 1], 1 medium (0.5, 0.9], 2 low (0.1, 0.5], 3 other."""
    t = np.asarray(throttle, dtype=np.float64)
    return np.select([t > 0.9, t > 0.5, t > 0.1], [0, 1, 2], default=3)


@dataclass
class RaceMetrics:
    """The metrics of one driver on one track.

    Attributes
    ----------
    track : str
    lap_times : ndarray of shape (laps,)
        Seconds per lap; NaN for a lap not finished within ``max_lap_steps``.
    shares : ndarray of shape (laps, 4)
        Share of each lap's steps at full, medium, low and other throttle (rows sum to 1).
    crashes : ndarray of int, shape (laps,)
    completed : int
        Laps finished (the race stops at the first lap that is not).
    """

    track: str
    lap_times: np.ndarray
    shares: np.ndarray
    crashes: np.ndarray
    completed: int

    def summary(self) -> dict:
        """Means over the finished laps (NaN if none): one row of :func:`race_table`."""
        done = slice(0, self.completed)
        row = {"track": self.track, "laps": self.completed}
        row["lap_time"] = float(np.mean(self.lap_times[done])) if self.completed else np.nan
        for k, name in enumerate(BINS):
            share = self.shares[done, k]
            row[f"{name}_throttle"] = float(share.mean()) if self.completed else np.nan
        row["crashes_per_lap"] = float(np.mean(self.crashes[done])) if self.completed else np.nan
        return row


def driver_policy(driver, env):
    """obs -> action of a driver on ``env``: its ``act_env(env)`` (it reads the car's state)
    if it has one, else its greedy ``act`` or the callable itself (``as_policy``)."""
    if callable(getattr(driver, "act_env", None)):
        return lambda _obs: driver.act_env(env)
    return as_policy(driver)


def race_metrics(
    driver,
    track,
    *,
    laps=7,
    seed=0,
    rays_see=KINDS,
    collide_with=KINDS,
    max_lap_steps=3000,
) -> RaceMetrics:
    """Drive ``laps`` laps of ``track`` and measure them; see the module docstring.

    Parameters
    ----------
    driver : agent, callable obs -> action, or object with ``act_env(env)``
    track : str or Track
    laps : int, default 7 (the thesis's)
    seed : int
        Seed of the env's reset (the tracks are fixed; a stochastic driver brings its own).
    rays_see, collide_with : tuple of str
        As for :class:`RaceTrack` (default: everything, the thesis's race).
    max_lap_steps : int, default 3000
        A lap not finished in this many steps (300 s) stops the race.
    """
    laps = check_int("laps", laps, low=1)
    max_lap_steps = check_int("max_lap_steps", max_lap_steps, low=1)
    tracks = resolve_tracks(track)
    if len(tracks) != 1:
        fail("track", "one track (race_table measures several)", track)
    track = tracks[0]
    env = RaceTrack(track=track, rays_see=rays_see, collide_with=collide_with)
    act = driver_policy(driver, env)
    lap_times = np.full(laps, np.nan)
    shares = np.zeros((laps, 4))
    crashes = np.zeros(laps, dtype=np.int64)
    obs, _ = env.reset(seed=check_int("seed", seed, low=0))
    completed = 0
    for lap in range(laps):  # a loop over the laps of one race
        counts = np.zeros(4)
        for _ in range(max_lap_steps):
            action = np.clip(np.asarray(act(obs), dtype=np.float64), -1.0, 1.0)
            counts[throttle_bins(action[0])] += 1
            obs, _, terminated, _, info = env.step(action)
            if info["crash"]:
                crashes[lap] += 1
            if terminated:
                obs, _ = env.reset()  # after a crash: back to the last checkpoint
                if info["lap"]:
                    break
        else:  # the lap was not finished in time
            shares[lap] = counts / counts.sum()
            break
        steps = counts.sum()
        lap_times[lap], shares[lap] = steps * DT, counts / steps
        completed += 1
    return RaceMetrics(track.name, lap_times, shares, crashes, completed)


def race_table(driver, tracks, **kwargs) -> list:
    """:meth:`RaceMetrics.summary` rows of ``driver`` on each of ``tracks`` (names or "seen")."""
    return [race_metrics(driver, t, **kwargs).summary() for t in resolve_tracks(tracks)]
