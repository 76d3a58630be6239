"""RaceTrack: a car with 16 distance sensors drives laps of a walled 2-D track (the racing thesis).

The environment of the thesis's Unity game (``../shared/seeds/003_d57cf37750195f0f.txt``,
chapter 3.2), in NumPy: the car sees only its 16 ray readings and sets throttle and steering;
the reward, written as the plain function :func:`race_reward`, is the thesis's::

    r = -0.5 [crash] + 0.005 * throttle [throttle > 0] + 0.1 [checkpoint] + 1 [lap]

>>> env = RaceTrack(track="track1")
>>> obs, info = env.reset(seed=0)
>>> obs.shape, obs.dtype, float(obs.min()) > 1.3
((16,), dtype('float32'), True)
>>> obs, reward, terminated, truncated, info = env.step(np.array([1.0, 0.0]))
>>> round(reward, 4), terminated, info["progress"]
(0.005, False, 0.0)

Physics, sensors and lap counting are :mod:`tinyrl.envs.race_cars` (many cars at once);
tracks are :mod:`tinyrl.envs.tracks`; :class:`tinyrl.envs.VectorRaceTrack` is the batched
version; :mod:`tinyrl.envs.race_metrics` scores a driver by the thesis's metrics.
"""

from __future__ import annotations

import numpy as np

from tinyrl._checks import check_choice, fail
from tinyrl.envs.core import Env, ResetNeeded
from tinyrl.envs.race_cars import (
    CRASH_DISTANCE,
    KINDS,
    RAY_LENGTH,
    RaceCars,
)
from tinyrl.envs.spaces import Box
from tinyrl.envs.tracks import SEEN, TRACK_NAMES, UNSEEN, Track, get_track

__all__ = ["RaceTrack", "race_reward", "resolve_tracks", "check_actions"]

CRASH_REWARD, THROTTLE_REWARD, CHECKPOINT_REWARD, LAP_REWARD = -0.5, 0.005, 0.1, 1.0


def race_reward(throttle, checkpoint, lap, crashed):
    """The thesis's reward (chapter 3.2.4); arrays of shape (C,) or scalars.

    ``-0.5`` on a crash, ``+0.005 * throttle`` when throttle > 0, ``+0.1`` per checkpoint
    crossed, ``+1`` for a lap. A crash and a lap both end the episode.
    """
    return (
        THROTTLE_REWARD * np.maximum(throttle, 0.0)
        + CHECKPOINT_REWARD * checkpoint
        + LAP_REWARD * lap
        + CRASH_REWARD * crashed
    )


def resolve_tracks(track):
    """``track`` as a list of Track: a name, Track, "seen", "unseen", "all" or a list of them."""
    groups = {"seen": SEEN, "unseen": UNSEEN, "all": TRACK_NAMES}
    if isinstance(track, str) and track in groups:
        track = groups[track]
    items = [track] if isinstance(track, (str, Track)) else track
    try:
        items = list(items)
    except TypeError:
        fail("track", "a track name, a Track, 'seen', 'unseen', 'all' or a list of them", track)
    if not items:
        fail("track", "at least one track", track)
    return [t if isinstance(t, Track) else get_track(t) for t in items]


def check_actions(actions, n):
    """``actions`` as a float64 array of shape (n, 2) in [-1, 1]: throttle and steering.

    Refused with a message naming ``action``: a wrong shape, a non-number, NaN or a value
    out of [-1, 1] (clip a Gaussian policy's sample first: ``np.clip(a, -1, 1)``).
    """
    name = "action" if n is None else "actions"
    shape = (2,) if n is None else (n, 2)
    a = np.asarray(actions)
    if a.shape != shape or a.dtype.kind not in "iuf":  # no bools: True is not a throttle
        fail(name, f"an array of numbers of shape {shape} (throttle, steering)", actions)
    a = a.astype(np.float64)
    ok = np.abs(a) <= 1.0  # False for NaN too
    if not ok.all():
        index = tuple(int(i) for i in np.argwhere(~ok)[0])
        fail(name, f"throttle and steering in [-1, 1] (bad entry at index {index})", actions)
    return a.reshape(-1, 2)


class RaceTrack(Env):
    """One car driving laps of a track, sensing walls, obstacles and cars with 16 rays.

    ## Action Space
    ``Box(-1, 1, (2,), float32)``: throttle (-1 full reverse, +1 full speed 10) and steering
    (-1 / +1 = the thesis's 45 degrees of wheel to the left / right: a turn of 100 degrees/s,
    the maximum turn speed). Outside [-1, 1], NaN or another shape is refused (ValueError).

    ## Observation Space
    ``Box(0, 20, (16,), float32)``: the distance along each ray to the nearest wall, obstacle
    or car (20 when nothing is within the ray's length of 20), rays at 0, 10, 20, 45, 90,
    135, 160, 170, 180, -10, -20, -45, -90, -135, -160, -170 degrees from the heading
    (positive to the right), in that order. ``rays_see`` limits what the rays see.

    ## Rewards
    :func:`race_reward`: -0.5 on a crash; +0.005 * throttle when throttle > 0; +0.1 per
    checkpoint; +1 for a lap (all added when several happen in one step).

    ## Starting State
    At the start line, heading along the road, on a track drawn from ``track`` with
    ``np_random`` (one track: always it). With ``respawn="checkpoint"`` (the thesis's
    training) the episode after a crash starts at the last checkpoint passed, with the
    lap's progress kept; ``reset(seed=...)`` always starts a fresh lap at the start line.
    ``options={"track": name}`` picks the track of a fresh lap.

    ## Episode End
    Terminated on a crash (a reading of a kind in ``collide_with`` below 1.3, or a step
    through a wall) and on a completed lap (every checkpoint in order, then the start
    line). ``make("RaceTrack-v0")`` truncates after 1000 steps (100 s; a lap of track1 at
    full speed takes about 200). Stepping a finished episode raises :class:`ResetNeeded`.

    Parameters
    ----------
    track : str, Track or list, default "track1"
        A name from ``tracks.TRACK_NAMES``, a :class:`Track`, ``"seen"``, ``"unseen"``,
        ``"all"``, or a list of names / Tracks (one drawn per fresh lap).
    rays_see, collide_with : tuple of str, default all of ("walls", "obstacles", "cars")
        What the rays see and what counts as a crash (the thesis's curriculum lessons).
    respawn : {"checkpoint", "start"}, default "checkpoint"
    render_mode : {None, "rgb_array"}
        ``render()`` draws the track, the car and its rays: a (400, 400, 3) uint8 image.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(
        self,
        *,
        track="track1",
        rays_see=KINDS,
        collide_with=KINDS,
        respawn="checkpoint",
        render_mode=None,
    ):
        self._check_render_mode(render_mode)
        self.tracks = resolve_tracks(track)
        self.respawn = check_choice("respawn", respawn, ["checkpoint", "start"])
        # one car: the grid lookup of nearby walls costs about what it saves (the benchmark)
        self.cars = RaceCars(
            self.tracks, 1, rays_see=rays_see, collide_with=collide_with, fast=False
        )
        self.action_space = Box(-1.0, 1.0, shape=(2,), dtype=np.float32)
        self.observation_space = Box(0.0, RAY_LENGTH, shape=(16,), dtype=np.float32)
        self._done, self._crashed, self._started = True, False, False
        self._obs = None

    @property
    def track(self) -> Track:
        """The track the car is on."""
        return self.tracks[int(self.cars.track_id[0])]

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        options = {} if options is None else dict(options)
        cars = self.cars
        if self._crashed and self.respawn == "checkpoint" and seed is None and not options:
            gate = int(cars.next_gate[0]) - 1  # the last gate passed (0 = the start line)
            cars.place(0, int(cars.track_id[0]), gate % (self.track.n_checkpoints + 1))
        else:
            if "track" in options:
                names = [t.name for t in self.tracks]
                name = check_choice("options['track']", options["track"], names)
                track_id = names.index(name)
            else:
                track_id = int(self.np_random.integers(len(self.tracks)))
            cars.place(0, track_id, 0)
            cars.next_gate[0] = 1
        self._done, self._crashed, self._started = False, False, True
        self._obs, _ = cars.sense()
        return self._obs[0].astype(np.float32), {"progress": float(cars.progress()[0])}

    def step(self, action):
        a = check_actions(action, None)  # (1, 2)
        if self._done:
            raise ResetNeeded(
                "RaceTrack.step: the episode has ended (or reset() was never called); "
                "call reset() before step()"
            )
        throttle, steer = a[:, 0], a[:, 1]
        checkpoint, lap, crossed_wall = self.cars.move(throttle, steer)
        self._obs, nearest = self.cars.sense()
        crashed = bool(crossed_wall[0] or nearest[0] < CRASH_DISTANCE)
        lap_done = bool(lap[0])
        reward = float(race_reward(throttle[0], checkpoint[0], lap_done, crashed))
        self._done, self._crashed = crashed or lap_done, crashed
        info = {
            "checkpoint": bool(checkpoint[0]),
            "lap": lap_done,
            "crash": crashed,
            "progress": 1.0 if lap_done else float(self.cars.progress()[0]),
        }
        return self._obs[0].astype(np.float32), reward, self._done, False, info

    def configure(self, *, rays_see, collide_with):
        """Switch what the rays see and what counts as a crash, from the next step on.

        For a curriculum: ``configure(rays_see=LESSONS[k][0], collide_with=LESSONS[k][1])``
        with :data:`tinyrl.envs.race_cars.LESSONS` (the thesis's three lessons).
        """
        self.cars.configure(rays_see, collide_with)

    def render(self):
        if self.render_mode is None:
            return None
        if not self._started:
            raise ResetNeeded("RaceTrack.render: call reset() before render()")
        from tinyrl.envs.race_rendering import race_frame

        return race_frame(self.track, self.cars, self._obs, car_ids=[0])
