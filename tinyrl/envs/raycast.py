"""Ray casting in 2-D: how far a ray goes before it meets a segment (the racing car's sensors).

A ray starts at point p and goes along a unit vector d: the points ``p + t d`` with t >= 0.
A segment joins a to b: the points ``a + u e`` with ``e = b - a`` and 0 <= u <= 1. They meet
where ``t d - u e = a - p = w``; with the 2-D cross product ``x × y = x_1 y_2 - x_2 y_1``
(Cramer's rule)::

    t = (w × e) / (d × e),      u = (w × d) / (d × e)

The ray hits the segment when ``d × e != 0`` (not parallel), ``t >= 0`` and ``0 <= u <= 1``;
t is then the distance, since |d| = 1. A sensor's reading is the smallest t over all
segments, capped at the ray's length (20 for the car: 20 means "nothing within reach").

:func:`ray_segment_distance` is that formula, written with NumPy arithmetic only, so the
same line works for one ray and one segment or, by broadcasting, for every car x every ray
x every segment at once (:func:`cast_rays`). :func:`cast_rays_loop` is the same computation
as a plain Python loop over rays and segments, the version a user would write first; the
tests hold the two to the same numbers and ``benchmarks/bench_racetrack.py`` times them.
The side module :mod:`tinyrl.envs.raycast_grid` only skips segments out of reach.

>>> import numpy as np
>>> wall = np.array([[5.0, -10.0, 5.0, 10.0]])        # x0, y0, x1, y1: the line x = 5
>>> cast_rays(np.zeros((1, 2)), np.array([[0.0, np.pi / 4, np.pi]]), wall, 20.0)
array([[ 5.        ,  7.07106781, 20.        ]])
"""

from __future__ import annotations

import math

import numpy as np

__all__ = [
    "cross",
    "ray_segment_distance",
    "segments_intersect",
    "cast_rays",
    "cast_rays_loop",
    "unit_vectors",
]


def cross(x, y):
    """The 2-D cross product ``x_1 y_2 - x_2 y_1`` over the last axis (size 2); broadcasts."""
    return x[..., 0] * y[..., 1] - x[..., 1] * y[..., 0]


def ray_segment_distance(p, d, a, b):
    """Distance t >= 0 along the ray ``p + t d`` (|d| = 1) to the segment [a, b]; inf on a miss.

    Parameters
    ----------
    p, d : ndarray of shape (..., 2)
        Ray origins and unit directions.
    a, b : ndarray of shape (..., 2)
        Segment ends. All four broadcast against each other.

    Returns
    -------
    ndarray of the broadcast shape without the last axis
    """
    e = b - a  # (..., 2) segment direction
    w = a - p  # (..., 2) ray origin to segment start
    denom = cross(d, e)  # 0 when the ray and the segment are parallel
    with np.errstate(divide="ignore", invalid="ignore"):
        t = cross(w, e) / denom  # distance along the ray (Cramer's rule)
        u = cross(w, d) / denom  # position along the segment, 0 at a, 1 at b
    hit = (denom != 0) & (t >= 0) & (u >= 0) & (u <= 1)
    return np.where(hit, t, np.inf)


def segments_intersect(p, q, a, b):
    """True where segment [p, q] crosses segment [a, b] (touching counts); broadcasts.

    The same formula with the ray replaced by the segment ``p + t (q - p)``, 0 <= t <= 1.
    Used for "did the car cross this checkpoint (or this wall) during its step".
    """
    d, e, w = q - p, b - a, a - p
    denom = cross(d, e)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = cross(w, e) / denom
        u = cross(w, d) / denom
    return (denom != 0) & (t >= 0) & (t <= 1) & (u >= 0) & (u <= 1)


def unit_vectors(angles):
    """``(cos angle, sin angle)`` stacked on a new last axis: shape (..., 2)."""
    return np.stack([np.cos(angles), np.sin(angles)], axis=-1)


def cast_rays(origins, angles, segments, max_distance, *, ignore=None):
    """Sensor readings of C origins x R ray angles against S segments, all at once.

    Parameters
    ----------
    origins : ndarray of shape (C, 2)
    angles : ndarray of shape (C, R)
        World angle of each ray (rad, counter-clockwise from +x).
    segments : ndarray of shape (S, 4) or (C, S, 4)
        ``x0, y0, x1, y1`` rows, shared by every origin or one set per origin.
    max_distance : float
        Ray length; a ray that hits nothing reads this.
    ignore : ndarray of bool, shape (C, S), optional
        Segments an origin does not see (e.g. a car's own body).

    Returns
    -------
    ndarray of shape (C, R)
        ``min(max_distance, min_s ray_segment_distance)``.
    """
    segments = np.asarray(segments, dtype=np.float64)
    if segments.ndim == 2:
        segments = segments[None]  # (1, S, 4), broadcast over origins
    p = origins[:, None, None, :]  # (C, 1, 1, 2)
    d = unit_vectors(angles)[:, :, None, :]  # (C, R, 1, 2)
    a = segments[:, None, :, 0:2]  # (C or 1, 1, S, 2)
    b = segments[:, None, :, 2:4]
    t = ray_segment_distance(p, d, a, b)  # (C, R, S)
    if ignore is not None:
        t = np.where(ignore[:, None, :], np.inf, t)
    if t.shape[-1] == 0:
        return np.full(angles.shape, float(max_distance))
    return np.minimum(t.min(axis=-1), max_distance)  # (C, R)


def cast_rays_loop(origins, angles, segments, max_distance, *, ignore=None):
    """:func:`cast_rays` as a plain Python loop over origins, rays and segments (a reference).

    The same formula, written with floats and :mod:`math`, one ray and one segment at a time.
    """
    origins = np.asarray(origins, dtype=np.float64).tolist()
    angles = np.asarray(angles, dtype=np.float64)
    segments = np.asarray(segments, dtype=np.float64)
    out = np.empty(angles.shape)
    for c, (px, py) in enumerate(origins):
        rows = (segments if segments.ndim == 2 else segments[c]).tolist()
        for r, angle in enumerate(angles[c].tolist()):
            dx, dy = math.cos(angle), math.sin(angle)
            best = float(max_distance)
            for s, (ax, ay, bx, by) in enumerate(rows):
                if ignore is not None and ignore[c, s]:
                    continue
                ex, ey, wx, wy = bx - ax, by - ay, ax - px, ay - py
                denom = dx * ey - dy * ex
                if denom == 0:
                    continue
                t = (wx * ey - wy * ex) / denom
                u = (wx * dy - wy * dx) / denom
                if t >= 0 and 0 <= u <= 1 and t < best:
                    best = t
            out[c, r] = best
    return out
