"""The Highway picture: the grid, the red car, the safety system's cells and the input patch.

As in the lecture's visualisation: the red car is you; the safety system's cells are yellow
where the car is free to go and red where it cannot move (ahead: it cannot speed up any more;
beside: it cannot change lanes); the cyan frame is the learning input (the patch the network
sees). One cell is 8 x 24 pixels, so a frame is (480, 168, 3), uint8.
"""

from __future__ import annotations

import math

import numpy as np

from tinyrl.envs.highway import (
    ACCELERATION,
    CAR_LENGTH,
    CELLS_PER_MPH,
    LANES,
    MAX_AHEAD,
    MAX_SIDE,
    SIDE_MARGIN,
    SPEED_LIMIT,
    gaps_ahead,
    pairs,
    side_free,
)
from tinyrl.envs.highway_obs import ROWS, occupancy_grid

__all__ = ["highway_frame", "safety_cells"]

CELL_H, CELL_W = 8, 24
ROAD, LINE, CAR, RED_CAR = (70, 70, 70), (150, 150, 150), (90, 140, 220), (200, 0, 0)
FREE, BLOCKED, PATCH = (255, 220, 0), (255, 120, 120), (0, 230, 230)


def safety_cells(roads):
    """The red car's safety cells on the (60, 7) grid, and whether each zone is blocked.

    Returns ``(zones, blocked)``: three lists of (row, lane) cells — ahead (the cells it would
    move into this step after speeding up), left and right (:func:`side_free`'s stretch) —
    and three bools: it cannot speed up, cannot go left, cannot go right.
    """
    d, dl, near = pairs(roads.lane, roads.x, roads.active)
    left_free, right_free = side_free(roads.lane, dl, near)
    gap = gaps_ahead(d, dl, roads.active)[0, 0]
    v, lane = roads.v[0, 0], int(roads.lane[0, 0])
    reach = math.ceil((min(v + ACCELERATION, SPEED_LIMIT)) * CELLS_PER_MPH)  # cells in one step
    ahead = [(MAX_AHEAD - 1 - i, lane) for i in range(min(reach, MAX_AHEAD))]
    side_rows = range(MAX_AHEAD - SIDE_MARGIN, MAX_AHEAD + CAR_LENGTH + SIDE_MARGIN)
    left = [(r, lane - 1) for r in side_rows] if lane > 0 else []
    right = [(r, lane + 1) for r in side_rows] if lane < LANES - 1 else []
    blocked = (bool(gap < reach), not bool(left_free[0, 0]), not bool(right_free[0, 0]))
    return (ahead, left, right), blocked


def highway_frame(env):
    """The picture of a reset :class:`~tinyrl.envs.highway.Highway`: (480, 168, 3) uint8."""
    r = env.roads
    grid = occupancy_grid(r.lane, r.x, r.v, r.active)[0, :, MAX_SIDE:-MAX_SIDE]  # (60, 7)
    cells = np.empty((ROWS, LANES, 3), dtype=np.uint8)
    cells[:] = ROAD
    (ahead, left, right), blocked = safety_cells(r)
    for zone, is_blocked in zip((ahead, left, right), blocked):
        for row, lane in zone:
            cells[row, lane] = BLOCKED if is_blocked else FREE
    cars = grid != SPEED_LIMIT
    cells[cars] = CAR
    cells[MAX_AHEAD : MAX_AHEAD + CAR_LENGTH, r.lane[0, 0]] = RED_CAR
    image = cells.repeat(CELL_H, axis=0).repeat(CELL_W, axis=1)  # (480, 168, 3)
    # cars are narrower than their lane: paint the road back at each car cell's sides
    car_px = (cars | (np.arange(ROWS)[:, None] < 0)).repeat(CELL_H, 0).repeat(CELL_W, 1)
    sides = np.zeros(CELL_W, dtype=bool)
    sides[:4] = sides[-4:] = True
    image[car_px & np.tile(sides, LANES)[None, :]] = ROAD
    image[:, ::CELL_W] = LINE  # lane lines
    _frame_patch(image, env, int(r.lane[0, 0]))
    return image


def _frame_patch(image, env, lane):
    """Draw the learning input's outline (the patch of the grid the network sees)."""
    top = (MAX_AHEAD - env.patches_ahead) * CELL_H
    bottom = (MAX_AHEAD + env.patches_behind) * CELL_H - 1
    left = max(lane - env.lanes_side, 0) * CELL_W
    right = min(lane + env.lanes_side + 1, LANES) * CELL_W - 1
    image[top : bottom + 1, [left, right]] = PATCH
    image[[top, bottom], left : right + 1] = PATCH
