"""Pictures of the race track drawn with NumPy: road, walls, checkpoints, obstacles, cars, rays.

The track (everything that does not move) is drawn once per track and size and cached; a
frame copies it and adds the cars and their rays (yellow, red below the crash distance).
"""

from __future__ import annotations

import numpy as np

from tinyrl.envs.race_cars import CRASH_DISTANCE, car_corners
from tinyrl.envs.raycast import unit_vectors
from tinyrl.envs.rendering import fill_convex_polygon

__all__ = ["race_frame", "track_image"]

GRASS, ROAD, WALL = (70, 130, 60), (110, 110, 110), (240, 240, 240)
GATE, START = (90, 160, 220), (255, 255, 255)
OBSTACLE, RAY, RAY_NEAR = (150, 60, 30), (250, 220, 60), (230, 40, 40)
CAR_COLOURS = [(220, 30, 30), (40, 80, 220), (250, 150, 20), (150, 40, 200), (20, 180, 180)]
_CACHE = {}


def _transform(track, size, margin=12):
    """World (x, y) -> pixel (row, col): the track's bounding box fitted into the square image."""
    lo = np.minimum(track.left_wall.min(axis=0), track.right_wall.min(axis=0))
    hi = np.maximum(track.left_wall.max(axis=0), track.right_wall.max(axis=0))
    scale = (size - 2 * margin) / float((hi - lo).max())
    offset = margin + ((size - 2 * margin) - scale * (hi - lo)) / 2

    def to_pixels(points):  # (..., 2) world -> (..., 2) (row, col)
        col = offset[0] + scale * (points[..., 0] - lo[0])
        row = size - (offset[1] + scale * (points[..., 1] - lo[1]))  # y up on screen
        return np.stack([row, col], axis=-1)

    return to_pixels


def _draw_lines(image, starts, ends, colour):
    """Paint the pixels along each line from ``starts`` to ``ends`` ((N, 2) row, col each)."""
    h, w = image.shape[:2]
    n = int(np.ceil(np.abs(ends - starts).max(initial=1.0))) + 1
    steps = np.linspace(0.0, 1.0, n)[None, :, None]  # (1, n, 1)
    points = starts[:, None, :] + steps * (ends - starts)[:, None, :]  # (N, n, 2)
    rows, cols = points[..., 0].astype(int).ravel(), points[..., 1].astype(int).ravel()
    inside = (rows >= 0) & (rows < h) & (cols >= 0) & (cols < w)
    image[rows[inside], cols[inside]] = colour


def track_image(track, size=400):
    """The track alone: a (size, size, 3) uint8 image (cached; do not modify the result)."""
    key = (id(track), size)
    if key not in _CACHE:
        px = _transform(track, size)
        image = np.full((size, size, 3), GRASS, dtype=np.uint8)
        left, right = px(track.left_wall), px(track.right_wall)
        for i in range(len(left)):  # the road as one quadrilateral per centre-line step
            j = (i + 1) % len(left)
            fill_convex_polygon(image, [left[i], left[j], right[j], right[i]], ROAD)
        gates = px(track.gates.reshape(-1, 2, 2))  # (n + 1, 2, 2)
        _draw_lines(image, gates[1:, 0], gates[1:, 1], GATE)
        _draw_lines(image, gates[:1, 0], gates[:1, 1], START)
        for square in px(track.obstacle_squares):
            fill_convex_polygon(image, square, OBSTACLE)
        _draw_lines(image, left, np.roll(left, -1, axis=0), WALL)
        _draw_lines(image, right, np.roll(right, -1, axis=0), WALL)
        _CACHE[key] = (image, px)
    return _CACHE[key][0]


def race_frame(track, cars, readings, *, car_ids=None, size=400, rays=True):
    """A frame of the cars on ``track`` with the rays of ``car_ids`` drawn.

    Parameters
    ----------
    track : Track
    cars : RaceCars
        Cars on other tracks are not drawn.
    readings : ndarray of shape (C, 16)
        The rays' readings (each ray is drawn up to its reading).
    car_ids : list of int, optional
        Cars whose rays are drawn (default: every car on the track).
    """
    image = track_image(track, size).copy()
    px = _CACHE[(id(track), size)][1]
    here = np.flatnonzero([cars.tracks[t] is track for t in cars.track_id])
    car_ids = here if car_ids is None else car_ids
    if rays:
        for i in car_ids:
            angles = cars.heading[i] - cars.ray_angles  # (R,)
            origin = np.array([cars.x[i], cars.y[i]])
            ends = origin + readings[i][:, None] * unit_vectors(angles)  # (R, 2)
            near = readings[i] < CRASH_DISTANCE
            start, stop = px(np.broadcast_to(origin, ends.shape)), px(ends)
            _draw_lines(image, start[~near], stop[~near], RAY)
            _draw_lines(image, start[near], stop[near], RAY_NEAR)
    bodies = car_corners(cars.x[here], cars.y[here], cars.heading[here])  # (n, 4, 2)
    for k, (i, body) in enumerate(zip(here, bodies)):
        scale = max(1.0, 3.0 / max(np.ptp(px(body), axis=0).max(), 1e-9))  # at least ~3 px
        centre = body.mean(axis=0)
        fill_convex_polygon(image, px(centre + scale * (body - centre)), CAR_COLOURS[i % 5])
    return image
