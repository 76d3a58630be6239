"""VectorRaceTrack: N racing cars stepped by one set of NumPy operations (SAME_STEP autoreset).

Each copy is one car running its own episodes of :class:`tinyrl.envs.RaceTrack` (same
physics, sensors, reward and respawn rule; :mod:`tinyrl.envs.race_cars` steps them all at
once). By default the cars neither see nor hit each other, so the copies are independent;
with ``"cars"`` in ``rays_see`` / ``collide_with`` the cars on one track race each other
(issue 17's multi-car tracks), starting from a grid behind the start line.

Autoreset mode SAME_STEP, as ``train_vector`` wants: on the step where copy i ends, ``obs[i]``
is the first observation of its next episode and ``info["final_obs"][i]`` the last one of
the finished episode (``info["_final_obs"]`` marks those copies). Copy i is truncated after
``max_episode_steps`` steps of an episode (then it restarts at the start line).

>>> envs = VectorRaceTrack(4, track="seen")
>>> obs, info = envs.reset(seed=0)
>>> obs.shape, obs.dtype
((4, 16), dtype('float32'))
>>> obs, reward, terminated, truncated, info = envs.step(np.tile([1.0, 0.0], (4, 1)))
>>> reward.round(4).tolist(), terminated.tolist()
([0.005, 0.005, 0.005, 0.005], [False, False, False, False])
"""

from __future__ import annotations

import numpy as np

from tinyrl._checks import check_choice, check_int
from tinyrl.envs.race_cars import CRASH_DISTANCE, RAY_LENGTH, RaceCars
from tinyrl.envs.racetrack import check_actions, race_reward, resolve_tracks
from tinyrl.envs.spaces import Box
from tinyrl.envs.vector import AutoresetMode, VectorEnv, batch_space

__all__ = ["VectorRaceTrack"]


class VectorRaceTrack(VectorEnv):
    """``num_envs`` cars, each its own RaceTrack episode, stepped together.

    Parameters
    ----------
    num_envs : int
    track : str, Track or list, default "track1"
        As for :class:`RaceTrack`; with several, each copy draws its track for each fresh lap.
    rays_see, collide_with : tuple of str, default ("walls", "obstacles")
        Add ``"cars"`` for cars that see / hit the other cars on their track.
    respawn : {"checkpoint", "start"}, default "checkpoint"
    max_episode_steps : int, default 1000
    fast : bool, default True
        Grid lookup of the nearby walls (same readings as without).
    render_mode : {None, "rgb_array"}
        ``render()`` returns a tuple of (400, 400, 3) frames, one per copy.
    """

    metadata = {
        "render_modes": ["rgb_array"],
        "render_fps": 10,
        "autoreset_mode": AutoresetMode.SAME_STEP,
    }

    def __init__(
        self,
        num_envs: int = 8,
        *,
        track="track1",
        rays_see=("walls", "obstacles"),
        collide_with=("walls", "obstacles"),
        respawn="checkpoint",
        max_episode_steps: int = 1000,
        fast: bool = True,
        render_mode=None,
    ):
        self.num_envs = check_int("num_envs", num_envs, low=1)
        self.max_episode_steps = check_int("max_episode_steps", max_episode_steps, low=1)
        self.respawn = check_choice("respawn", respawn, ["checkpoint", "start"])
        self.render_mode = check_choice("render_mode", render_mode, [None, "rgb_array"])
        self.tracks = resolve_tracks(track)
        self.cars = RaceCars(
            self.tracks, self.num_envs, rays_see=rays_see, collide_with=collide_with, fast=fast
        )
        self.single_action_space = Box(-1.0, 1.0, shape=(2,), dtype=np.float32)
        self.single_observation_space = Box(0.0, RAY_LENGTH, shape=(16,), dtype=np.float32)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.steps = np.zeros(self.num_envs, dtype=np.int64)
        self._obs = None

    def _fresh_lap(self, i):
        """Copy i starts a lap at the start line, on a track drawn with ``np_random``."""
        self.cars.place(i, int(self.np_random.integers(len(self.tracks))), 0, slot=i)
        self.cars.next_gate[i] = 1
        self.steps[i] = 0

    def reset(self, *, seed=None, options=None):
        self._seed(seed)
        for i in range(self.num_envs):
            self._fresh_lap(i)
        self._obs, _ = self.cars.sense()
        return self._obs.astype(np.float32), {"progress": self.cars.progress()}

    def step(self, actions):
        if self._obs is None:
            raise ValueError("VectorRaceTrack.step: call reset() before step()")
        a = check_actions(actions, self.num_envs)  # (N, 2)
        throttle, steer = a[:, 0], a[:, 1]
        cars = self.cars
        checkpoint, lap, crossed_wall = cars.move(throttle, steer)
        self._obs, nearest = cars.sense()
        crashed = crossed_wall | (nearest < CRASH_DISTANCE)
        reward = race_reward(throttle, checkpoint, lap, crashed)  # (N,) float64
        progress = np.where(lap, 1.0, cars.progress())
        terminated = crashed | lap
        self.steps += 1
        truncated = ~terminated & (self.steps >= self.max_episode_steps)
        info = {"checkpoint": checkpoint, "lap": lap, "crash": crashed, "progress": progress}
        done = terminated | truncated
        obs = self._obs.astype(np.float32)
        if done.any():  # SAME_STEP autoreset
            info["final_obs"], info["_final_obs"] = obs.copy(), done.copy()
            for i in np.flatnonzero(done):
                if crashed[i] and self.respawn == "checkpoint":
                    gate = int(cars.next_gate[i]) - 1  # the last gate passed, progress kept
                    cars.place(i, int(cars.track_id[i]), gate)
                    self.steps[i] = 0
                else:
                    self._fresh_lap(i)
            self._obs, _ = cars.sense()
            obs = self._obs.astype(np.float32)
        return obs, reward, terminated, truncated, info

    def configure(self, *, rays_see, collide_with):
        """Switch what the rays see and what counts as a crash, from the next step on.

        For a curriculum: ``configure(rays_see=LESSONS[k][0], collide_with=LESSONS[k][1])``
        with :data:`tinyrl.envs.race_cars.LESSONS` (the thesis's three lessons).
        """
        self.cars.configure(rays_see, collide_with)

    def render(self):
        """A tuple of (400, 400, 3) uint8 frames, one per copy (None without render_mode)."""
        if self.render_mode is None:
            return None
        if self._obs is None:
            raise ValueError("VectorRaceTrack.render: call reset() before render()")
        from tinyrl.envs.race_rendering import race_frame

        return tuple(
            race_frame(self.cars.tracks[t], self.cars, self._obs, car_ids=[i])
            for i, t in enumerate(self.cars.track_id)
        )
