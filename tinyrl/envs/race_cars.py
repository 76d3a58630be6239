"""The racing cars' physics, sensors and lap counting, for C cars at once (the thesis's facts).

Per car, per step of ``DT = 0.1`` s (the thesis's decision period: 5 physics frames of 0.02 s):

- **Motion** (:func:`car_step`): speed ``v = throttle * 10`` (maximum speed 10) and yaw rate
  ``-steer * 100`` degrees/s (maximum turn speed 100; steer +1 is the thesis's 45 degrees of
  wheel to the right, so it turns clockwise). The speed follows the throttle at once, as the
  thesis's movement script sets the velocity, so the 16 rays are all a policy needs to see;
  the turn rate does not depend on the speed, so slowing down tightens the turning circle
  (radius ``v / (100 deg/s)``: 5.7 at full speed). Integrated with the midpoint heading.
- **Sensors** (:func:`tinyrl.envs.raycast.cast_rays`): 16 rays of length 20 from the car's
  centre at ``RAY_ANGLES_DEG`` (positive = to the right, the thesis's order), each reading the
  distance to the nearest wall, obstacle or other car's body (a 2 x 1 rectangle), 20 if none.
- **Crash**: a reading below 1.3 for a kind in ``collide_with`` (or the step's path crossing
  a wall or obstacle, so nothing thin is driven through between two rays).
- **Laps**: gate 0 is the start line, gates 1..n the checkpoints; a car must cross them in
  order, in the direction of travel (driving backwards earns nothing). Crossing the next
  checkpoint counts one; crossing the start line after the last checkpoint is a lap.

``rays_see`` and ``collide_with`` take kinds from ``("walls", "obstacles", "cars")``: the
thesis's curriculum lessons are ``LESSONS[0]`` = ``("walls",)`` for both, ``LESSONS[1]`` =
``("walls", "obstacles")`` for both, ``LESSONS[2]`` = all three; ``configure`` switches them
between steps. Cars may be on different tracks; a car sees and hits only cars on its own
track.
"""

from __future__ import annotations

import math

import numpy as np

from tinyrl._checks import check_index, fail
from tinyrl.envs.raycast import ray_segment_distance, segments_intersect, unit_vectors
from tinyrl.envs.raycast_grid import SegmentGrid

__all__ = [
    "RAY_ANGLES_DEG",
    "RAY_LENGTH",
    "CRASH_DISTANCE",
    "MAX_SPEED",
    "MAX_TURN_RATE_DEG",
    "DT",
    "KINDS",
    "LESSONS",
    "car_step",
    "car_corners",
    "check_kinds",
    "RaceCars",
]

RAY_ANGLES_DEG = np.array(
    [0, 10, 20, 45, 90, 135, 160, 170, 180, -10, -20, -45, -90, -135, -160, -170], dtype=float
)
RAY_LENGTH = 20.0
CRASH_DISTANCE = 1.3
MAX_SPEED = 10.0
MAX_TURN_RATE_DEG = 100.0
DT = 0.1
CAR_LENGTH, CAR_WIDTH = 2.0, 1.0
KINDS = ("walls", "obstacles", "cars")
# The thesis's curriculum (chapter 3.3.3), config_number -> (rays_see, collide_with)
LESSONS = {
    0: (("walls",), ("walls",)),  # rays see walls; hitting obstacles and cars is ignored
    1: (("walls", "obstacles"), ("walls", "obstacles")),  # car collisions ignored
    2: (KINDS, KINDS),  # everything seen, every collision counts
}
CAR = 2  # segment kind of a car body (walls 0 and obstacles 1 come from tracks.py)


def car_step(x, y, heading, throttle, steer, dt=DT):
    """One step of the car kinematics; every argument an array of shape (C,) (or a float).

    ``v = 10 * throttle``, ``omega = -radians(100) * steer`` and, with the midpoint heading
    ``h = heading + omega dt / 2``: ``x += v dt cos h``, ``y += v dt sin h``,
    ``heading += omega dt``.
    """
    v = MAX_SPEED * throttle
    omega = -math.radians(MAX_TURN_RATE_DEG) * steer
    middle = heading + 0.5 * omega * dt
    return x + v * dt * np.cos(middle), y + v * dt * np.sin(middle), heading + omega * dt


def car_corners(x, y, heading):
    """The four corners of each car's 2 x 1 body: shape (C, 4, 2)."""
    forward = unit_vectors(heading) * (CAR_LENGTH / 2)  # (C, 2)
    left = np.stack([-forward[:, 1], forward[:, 0]], axis=1) * (CAR_WIDTH / CAR_LENGTH)
    centre = np.stack([x, y], axis=1)
    return np.stack(
        [
            centre + forward + left,
            centre + forward - left,
            centre - forward - left,
            centre - forward + left,
        ],
        axis=1,
    )


def check_kinds(name, kinds, *, allow_empty=True):
    """``kinds`` as a tuple of names from :data:`KINDS` (a ValueError naming ``name`` otherwise).

    ``collide_with=()`` is a car that never crashes; ``rays_see`` needs at least one kind
    (``allow_empty=False``): rays that see nothing read nothing."""
    what = f"a tuple of {'' if allow_empty else 'one or more '}kinds from {KINDS}"
    if (
        isinstance(kinds, str)
        or not isinstance(kinds, (tuple, list, set, frozenset))
        or not all(isinstance(k, str) and k in KINDS for k in kinds)
        or not (allow_empty or kinds)
    ):
        fail(name, what, kinds)
    return tuple(k for k in KINDS if k in kinds)


class RaceCars:
    """C cars, each on one of ``tracks``, stepped, sensed and lap-counted together.

    Parameters
    ----------
    tracks : sequence of Track
    n_cars : int
    rays_see, collide_with : tuple of str
        Kinds from ``("walls", "obstacles", "cars")``.
    fast : bool, default True
        Test only the segments near each car (:mod:`tinyrl.envs.raycast_grid`); False tests
        every segment of the track (the plain version; same readings).

    Attributes
    ----------
    x, y, heading : ndarray of shape (C,)
        Pose of each car (heading in rad, counter-clockwise from +x).
    track_id : ndarray of int, shape (C,)
        Index into ``tracks``.
    next_gate : ndarray of int, shape (C,)
        The gate each car must cross next: 1..n checkpoints, n + 1 the start line (lap).
    """

    def __init__(self, tracks, n_cars, *, rays_see=KINDS, collide_with=KINDS, fast=True):
        self.tracks = list(tracks)
        self.n_cars = int(n_cars)
        self.configure(rays_see, collide_with)
        n_tracks = len(self.tracks)
        n_walls = max(len(t.walls) for t in self.tracks)
        n_obstacles = max(len(t.obstacle_segments) for t in self.tracks)
        # Each track's walls padded to one size plus a last zero-length segment that no ray
        # hits (index n_walls, also the padding of the grid's rows); obstacles likewise.
        self.walls = np.zeros((n_tracks, n_walls + 1, 4))  # (T, W + 1, 4)
        self.obstacles = np.zeros((n_tracks, n_obstacles, 4))  # (T, O, 4)
        n_gates = max(t.n_checkpoints for t in self.tracks) + 1
        self.gates = np.zeros((n_tracks, n_gates, 4))  # (T, G, 4)
        self.gate_forward = np.zeros((n_tracks, n_gates, 2))  # (T, G, 2) direction of travel
        self.n_checkpoints = np.array([t.n_checkpoints for t in self.tracks])  # (T,)
        for k, track in enumerate(self.tracks):
            self.walls[k, : len(track.walls)] = track.walls
            self.obstacles[k, : len(track.obstacle_segments)] = track.obstacle_segments
            self.gates[k, : len(track.gates)] = track.gates
            self.gate_forward[k, : len(track.gates)] = track.tangents[track.gate_index]
        self.grid = None
        if fast:  # the side module: only the walls within reach of each cell, where the
            # reach covers a ray from anywhere the car gets to in one step (<= 10 * 0.1)
            self.grid = SegmentGrid(
                [t.walls for t in self.tracks],
                reach=RAY_LENGTH + MAX_SPEED * DT,
                cell=4.0,
                pad_index=n_walls,
            )
        self._near = None  # walls near each car, looked up at the start of its last move
        self.ray_angles = np.radians(RAY_ANGLES_DEG)  # (R,)
        c = self.n_cars
        self.x, self.y, self.heading = np.zeros(c), np.zeros(c), np.zeros(c)
        self.track_id = np.zeros(c, dtype=np.int64)
        self.next_gate = np.ones(c, dtype=np.int64)

    def configure(self, rays_see, collide_with):
        """Set what the rays see and what counts as a crash (e.g. a curriculum lesson)."""
        self.rays_see = check_kinds("rays_see", rays_see, allow_empty=False)
        self.collide_with = check_kinds("collide_with", collide_with)
        self.see_mask = np.array([k in self.rays_see for k in KINDS])
        self.collide_mask = np.array([k in self.collide_with for k in KINDS])
        self.needed = self.see_mask | self.collide_mask  # kinds worth casting rays at
        self.with_cars = self.n_cars > 1 and bool(self.needed[CAR])

    def nearby_walls(self, rows=slice(None)):
        """The wall segments of each car (of ``rows``, default all): (C, K, 4).

        All of its track's walls, or with ``fast`` only those the grid lists for the car's
        cell (the same readings: the others are out of reach).
        """
        track_id = self.track_id[rows]
        if self.grid is None:
            return self.walls[track_id]
        points = np.stack([self.x[rows], self.y[rows]], axis=1)  # (C, 2)
        index = self.grid.candidates(points, track_id)  # (C, K)
        return self.walls[track_id[:, None], index]

    def place(self, i, track_id, gate=0, *, slot=None):
        """Put car i on track ``track_id`` at ``gate`` (0 = start line), heading along the road.

        When cars see or hit each other, ``slot`` k puts car i on the k-th place of a
        starting grid behind the gate (2 abreast, 3 apart), so that they do not start on top
        of each other; ``slot=None`` puts it on the centre line at the gate.
        """
        track = self.tracks[track_id]
        index = track.gate_index[check_index("gate", gate, track.n_checkpoints + 1)]
        lateral = 0.0
        if self.with_cars and slot is not None:
            index -= 3 * (slot // 2) + 1
            lateral = 1.6 if slot % 2 == 0 else -1.6
        self.x[i], self.y[i], self.heading[i] = track.pose(index, lateral)
        self.track_id[i] = track_id
        self._near = None

    def place_clear(self, i, track_id, gate=0, *, clearance=4.0):
        """:meth:`place` car i at ``gate``, or, when cars see or hit each other and another
        car is within ``clearance`` of that spot, on the first free place of the starting
        grid behind it (so that a car put back does not land on another one)."""
        if not self.with_cars:
            return self.place(i, track_id, gate)
        others = (np.arange(self.n_cars) != i) & (self.track_id == track_id)
        for slot in [None, *range(2 * self.n_cars)]:
            self.place(i, track_id, gate, slot=slot)
            gaps = np.hypot(self.x[others] - self.x[i], self.y[others] - self.y[i])
            if gaps.size == 0 or gaps.min() >= clearance:
                return None
        return None  # every place taken: the last one tried

    def _bodies(self):
        """Edges of every car body (C, 4C, 4) and which a car must ignore (C, 4C) bool."""
        c = self.n_cars
        corners = car_corners(self.x, self.y, self.heading)  # (C, 4, 2)
        edges = np.concatenate([corners, np.roll(corners, -1, axis=1)], axis=2)  # (C, 4, 4)
        owner = np.repeat(np.arange(c), 4)  # (4C,) the car each edge belongs to
        other = (owner[None, :] != np.arange(c)[:, None]) & (
            self.track_id[owner][None, :] == self.track_id[:, None]
        )  # (C, 4C): bodies of the other cars on the same track
        return np.broadcast_to(edges.reshape(1, 4 * c, 4), (c, 4 * c, 4)), ~other

    def distances(self, ids=None):
        """Ray readings per kind (walls, obstacles, cars): ndarray of shape (C, R, 3), <= 20.

        For the cars ``ids`` only (an index array) if given. A kind that is neither seen nor
        collided with is not cast at (it reads 20).
        """
        rows = slice(None) if ids is None else np.asarray(ids)
        near, self._near = self._near, None  # the last move's lookup serves one sense()
        x, y, heading = self.x[rows], self.y[rows], self.heading[rows]
        c, r = len(x), len(self.ray_angles)
        groups = [
            (near[rows] if near is not None else self.nearby_walls(rows))
            if self.needed[0]
            else np.zeros((c, 0, 4)),
            self.obstacles[self.track_id[rows]] if self.needed[1] else np.zeros((c, 0, 4)),
        ]
        ignore = None
        if self.with_cars:
            bodies, ignore = self._bodies()
            groups.append(bodies[rows])
            ignore = ignore[rows]
        ends = np.cumsum([0] + [g.shape[1] for g in groups])  # where each kind's columns end
        segments = np.concatenate(groups, axis=1)  # (C, S, 4)
        angles = heading[:, None] - self.ray_angles[None, :]  # (C, R), + = to the right
        p = np.stack([x, y], axis=1)[:, None, None, :]  # (C, 1, 1, 2)
        d = unit_vectors(angles)[:, :, None, :]  # (C, R, 1, 2)
        t = ray_segment_distance(p, d, segments[:, None, :, 0:2], segments[:, None, :, 2:4])
        if ignore is not None:
            t[:, :, ends[2] :] = np.where(ignore[:, None, :], np.inf, t[:, :, ends[2] :])
        per_kind = np.full((c, r, 3), RAY_LENGTH)
        for k in range(len(groups)):
            per_kind[:, :, k] = np.min(t[:, :, ends[k] : ends[k + 1]], axis=-1, initial=RAY_LENGTH)
        return per_kind  # (C, R, 3)

    def sense(self, ids=None):
        """``(obs, nearest)``: readings of the kinds in ``rays_see`` (C, R) and, per car, the
        nearest thing of a kind in ``collide_with`` (C,); for the cars ``ids`` if given."""
        per_kind = self.distances(ids)  # (C, R, 3)
        obs = per_kind[:, :, self.see_mask].min(axis=-1)  # (C, R)
        colliders = per_kind[:, :, self.collide_mask]  # (C, R, kinds that count)
        nearest = colliders.min(axis=(1, 2), initial=np.inf)  # (C,); inf: nothing counts
        return obs, nearest

    def move(self, throttle, steer):
        """Step every car; returns ``(checkpoint, lap, crossed_wall)``, bool arrays (C,)."""
        x0, y0 = self.x.copy(), self.y.copy()
        near = self.nearby_walls() if self.needed[0] else None  # valid for this whole step
        solid = []  # what the car must not drive through
        if self.collide_mask[0]:
            solid.append(near)
        if self.collide_mask[1]:
            solid.append(self.obstacles[self.track_id])
        self.x, self.y, self.heading = car_step(self.x, self.y, self.heading, throttle, steer)
        start = np.stack([x0, y0], axis=1)[:, None, :]  # (C, 1, 2)
        end = np.stack([self.x, self.y], axis=1)[:, None, :]
        crossed_wall = np.zeros(self.n_cars, dtype=bool)
        if solid:
            segments = np.concatenate(solid, axis=1)  # (C, S, 4)
            hits = segments_intersect(start, end, segments[..., 0:2], segments[..., 2:4])
            crossed_wall = hits.any(axis=1)
        n_checkpoints = self.n_checkpoints[self.track_id]  # (C,)
        gate = self.next_gate % (n_checkpoints + 1)  # (C,) index of the gate to cross
        gates = self.gates[self.track_id, gate]  # (C, 4)
        forward = self.gate_forward[self.track_id, gate]  # (C, 2)
        step = end[:, 0] - start[:, 0]  # (C, 2)
        crossed = segments_intersect(start[:, 0], end[:, 0], gates[:, 0:2], gates[:, 2:4]) & (
            (step * forward).sum(axis=1) > 0
        )  # through the gate in the direction of travel
        lap = crossed & (self.next_gate == n_checkpoints + 1)
        checkpoint = crossed & ~lap
        self.next_gate = np.where(crossed, self.next_gate + 1, self.next_gate)
        self._near = near  # the next sense() may use it: no car moved more than the margin
        return checkpoint, lap, crossed_wall

    def progress(self):
        """Share of the lap done by each car: (checkpoints passed) / (checkpoints + 1), (C,)."""
        return (self.next_gate - 1) / (self.n_checkpoints[self.track_id] + 1)
