"""What the Highway's network sees: the lecture's occupancy grid, the input patch, the window.

The grid (:func:`occupancy_grid`) holds in each cell the speed (mph) of the car in it, the
speed limit (80) where the cell is empty and ``AGENT_VALUE`` (200, far above the limit) on the
red car's three cells; two columns of off-road cells on each side read 0. The input patch
(:func:`grid_patch`) is cut from it by lanes side / patches ahead / patches behind, and
:class:`InputWindow` stacks the last ``temporal_window`` patches and actions.
"""

from __future__ import annotations

import numpy as np

from tinyrl.envs.highway import (
    AGENT_VALUE,
    CAR_LENGTH,
    LANES,
    MAX_AHEAD,
    MAX_BEHIND,
    MAX_SIDE,
    SIDE_MARGIN,
    SPEED_LIMIT,
)

__all__ = ["occupancy_grid", "grid_patch", "lane_change_allowed", "InputWindow", "ROWS"]

ROWS = MAX_AHEAD + MAX_BEHIND


def occupancy_grid(lane, x, v, active):
    """The lecture's map with the off-road lanes: (roads, 60, 7 + 2 * 3).

    Row 0 is 50 cells ahead of the red car's front (row 50); road lanes are columns 3-9. A
    cell holds the speed (mph) of the car in it, ``SPEED_LIMIT`` when empty, ``AGENT_VALUE`` on
    the red car's three cells, 0 off the road. Positions relative to the red car.
    """
    B, K = lane.shape
    grid = np.zeros((B, ROWS, LANES + 2 * MAX_SIDE))
    grid[:, :, MAX_SIDE : MAX_SIDE + LANES] = SPEED_LIMIT
    rows = (MAX_AHEAD - np.rint(x).astype(np.int64))[..., None] + np.arange(CAR_LENGTH)
    value = np.where(np.arange(K) == 0, AGENT_VALUE, v)  # (B, K)
    show = active[..., None] & (rows >= 0) & (rows < ROWS)  # (B, K, 3)
    cell = (np.arange(B)[:, None, None] * ROWS + rows) * (LANES + 2 * MAX_SIDE)
    cell += (lane + MAX_SIDE)[..., None]
    grid.reshape(-1)[cell[show]] = np.broadcast_to(value[..., None], show.shape)[show]
    return grid


def grid_patch(grid, lane, lanes_side, patches_ahead, patches_behind):
    """The network's input: rows ``patches_ahead`` above the red car's front to
    ``patches_behind`` from the front back, lanes ``lane - lanes_side .. lane + lanes_side``.

    grid (roads, 60, 13) from :func:`occupancy_grid`, lane (roads,) ->
    (roads, patches_ahead + patches_behind, 2 lanes_side + 1).
    """
    rows = np.arange(MAX_AHEAD - patches_ahead, MAX_AHEAD + patches_behind)
    cols = (lane + MAX_SIDE)[:, None] + np.arange(-lanes_side, lanes_side + 1)  # (roads, W)
    return grid[np.arange(len(lane))[:, None, None], rows[None, :, None], cols[:, None, :]]


def lane_change_allowed(grid, lane, direction):
    """The safety system's lane-change rule read off the (60, 7) grid in mph: the lane
    ``lane + direction`` (direction -1 left, +1 right) is on the road and its cells beside the
    red car (rows 50-52), ``SIDE_MARGIN`` rows ahead of its front and behind its tail, are all
    empty (hold the speed limit). The env applies the same rule to the exact positions, which
    the grid rounds to whole cells."""
    target = lane + direction
    if not 0 <= target < LANES:
        return False
    rows = slice(MAX_AHEAD - SIDE_MARGIN, MAX_AHEAD + CAR_LENGTH + SIDE_MARGIN)
    return bool(np.all(grid[rows, target] == SPEED_LIMIT))


class InputWindow:
    """The temporal window of B red cars: the last ``T + 1`` patches and ``T`` actions.

    ``obs()`` is (B, (T + 1) S + 5 T) float32: patches oldest first, then the one-hot actions
    oldest first; patch values divided by the speed limit when ``normalize``.
    """

    def __init__(self, temporal_window, normalize):
        self.T, self.normalize = temporal_window, normalize

    def start(self, patch, rows=slice(None)):
        """(Re)start rows ``rows``: every past patch is the first one, no past action."""
        if isinstance(rows, slice):
            self.patches = np.repeat(patch[:, None], self.T + 1, axis=1)  # (B, T+1, S)
            self.actions = np.zeros((len(patch), self.T, 5))  # (B, T, 5)
        else:
            self.patches[rows] = patch[rows, None]
            self.actions[rows] = 0.0

    def push(self, patch, action):
        """Add this step's patch (B, S) and the actions (B,) that led to it."""
        self.patches[:, :-1] = self.patches[:, 1:]
        self.patches[:, -1] = patch
        if self.T:
            self.actions[:, :-1] = self.actions[:, 1:]
            self.actions[:, -1] = np.eye(5)[action]

    def obs(self):
        B = len(self.patches)
        patches = self.patches.reshape(B, -1) / (SPEED_LIMIT if self.normalize else 1.0)
        return np.concatenate([patches, self.actions.reshape(B, -1)], axis=1).astype(np.float32)
