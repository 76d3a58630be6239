"""A speed-up of the ray casting: only test the segments that a ray from this cell can reach.

A uniform grid of square cells covers the segments' bounding box widened by the ray length
``reach``. For each cell the table keeps every segment whose bounding box, widened by
``reach``, overlaps the cell: a superset of the segments that any ray of length ``reach``
from a point of the cell can hit. So the minimum over a cell's candidates equals the
minimum over all segments once capped at ``reach`` (the readings agree exactly; the tests
check it bit for bit against :func:`tinyrl.envs.raycast.cast_rays`). A point outside the
grid is farther than ``reach`` from every segment and gets the last row: no candidates.

Rows are padded with ``pad_index`` (the caller's index of a zero-length segment, which no
ray hits) to the longest row.

>>> import numpy as np
>>> walls = np.array([[0.0, 0.0, 1.0, 0.0], [50.0, 0.0, 51.0, 0.0]])
>>> grid = SegmentGrid([walls], reach=20.0, cell=10.0, pad_index=2)     # one track
>>> points = np.array([[0.5, 5.0], [25.0, 0.0], [500.0, 0.0]])     # near 0, near both, outside
>>> grid.candidates(points, np.array([0, 0, 0]))
array([[0, 2],
       [0, 1],
       [2, 2]])
"""

from __future__ import annotations

import numpy as np

__all__ = ["SegmentGrid"]


class SegmentGrid:
    """Cells of side ``cell`` listing the segments within ``reach`` of them, for T tracks.

    Parameters
    ----------
    segment_sets : list of ndarray of shape (S_t, 4)
        One set of segments per track (indices in a row refer to that track's set).
    reach : float
        The ray length (plus how far a car may move before the table is looked up again).
    cell : float, default 8.0
    pad_index : int
        Index that fills short rows (a segment that is never hit).

    Attributes
    ----------
    table : ndarray of int, shape (total cells + 1, K)
        Candidate indices per cell, the tracks' cells one after the other; the last row (all
        ``pad_index``) is "outside the grid".
    """

    def __init__(self, segment_sets, *, reach, cell=8.0, pad_index):
        self.cell = float(cell)
        origins, shapes, overlaps = [], [], []
        for segments in segment_sets:
            segments = np.asarray(segments, dtype=np.float64)
            lo = np.minimum(segments[:, 0:2], segments[:, 2:4])  # (S, 2) bounding boxes
            hi = np.maximum(segments[:, 0:2], segments[:, 2:4])
            origin = lo.min(axis=0) - reach
            shape = np.ceil((hi.max(axis=0) + reach - origin) / self.cell).astype(int) + 1
            # a cell and a widened box overlap when they overlap along x and along y
            along = [
                (origin[k] + self.cell * np.arange(shape[k])[:, None] <= hi[None, :, k] + reach)
                & (
                    origin[k] + self.cell * (np.arange(shape[k])[:, None] + 1)
                    >= lo[None, :, k] - reach
                )
                for k in (0, 1)
            ]  # (nx, S) and (ny, S)
            overlaps.append((along[0][:, None, :] & along[1][None, :, :]).reshape(-1, len(lo)))
            origins.append(origin)
            shapes.append(shape)
        self.origins, self.shapes = np.array(origins), np.array(shapes)  # (T, 2) each
        sizes = self.shapes[:, 0] * self.shapes[:, 1]
        self.offsets = np.concatenate([[0], np.cumsum(sizes)[:-1]])  # (T,) first row per track
        width = max(max(int(o.sum(axis=1).max()) for o in overlaps), 1)
        self.table = np.full((int(sizes.sum()) + 1, width), pad_index, dtype=np.int64)
        for offset, overlap in zip(self.offsets, overlaps):
            rows, found = np.nonzero(overlap)  # row-major: each row's segments in order
            first = np.searchsorted(rows, rows)  # where each row's run starts
            self.table[offset + rows, np.arange(len(rows)) - first] = found

    def cells(self, points, track_id):
        """Row of ``table`` for each point (C, 2) on track ``track_id`` (C,); last row outside."""
        origin, shape = self.origins[track_id], self.shapes[track_id]  # (C, 2) each
        ij = np.floor((points - origin) / self.cell).astype(np.int64)  # (C, 2)
        inside = np.all((ij >= 0) & (ij < shape), axis=1)
        rows = self.offsets[track_id] + ij[:, 0] * shape[:, 1] + ij[:, 1]
        return np.where(inside, rows, len(self.table) - 1)

    def candidates(self, points, track_id):
        """Candidate segment indices for each point: (C, K)."""
        return self.table[self.cells(points, track_id)]
