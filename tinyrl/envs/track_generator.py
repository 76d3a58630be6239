"""Random race tracks from a seed: the outline of a chain of grid cells, corners rounded.

>>> track = generate_track(3)
>>> track.name, track.n_checkpoints >= 3, len(track.obstacle_s) <= 3
('random3', True, True)
"""

from __future__ import annotations

import numpy as np

from tinyrl._checks import check_int, check_number
from tinyrl.envs.tracks import track_from_pieces, turning_angles

__all__ = ["generate_track"]


def _cell_outline(cells):
    """The outline of a set of grid cells as corner points, counter-clockwise, or None.

    None when the cells do not make one simple loop (a hole, or cells touching only at a
    corner). Each cell (i, j) contributes its sides that no neighbour covers.
    """
    nxt = {}
    for i, j in cells:
        sides = [
            ((i, j), (i + 1, j), (i, j - 1)),  # bottom side, if no cell below
            ((i + 1, j), (i + 1, j + 1), (i + 1, j)),  # right
            ((i + 1, j + 1), (i, j + 1), (i, j + 1)),  # top
            ((i, j + 1), (i, j), (i - 1, j)),  # left
        ]
        for start, end, neighbour in sides:
            if neighbour not in cells:
                if start in nxt:
                    return None  # two sides leave one vertex: cells touch at a corner
                nxt[start] = end
    first = min(nxt)
    loop, v = [first], nxt[first]
    while v != first:
        loop.append(v)
        v = nxt[v]
    if len(loop) != len(nxt):
        return None  # more than one loop: the cells enclose a hole
    loop = np.array(loop, dtype=float)
    turn = turning_angles(loop)
    return loop[turn > 1e-9]  # the corners


def generate_track(seed, *, name=None, n_cells=7, cell=24.0, obstacles=3):
    """A random track from ``seed``: the outline of a few grid cells with rounded corners.

    The thesis's generator picks a chain of neighbouring Voronoi cells, takes the outline of
    their union and smooths it. Here the cells are squares of side ``cell``: starting from one,
    ``n_cells`` times a random free neighbour of a random chosen cell joins; the outline's
    corners (all of 90 degrees, left or right) are rounded with arcs of random radius 5 to
    11 (at most half of each edge), so that the tight ones make a driver slow down (at full
    speed the car turns on a circle of radius 5.7). Direction of travel, start line (on the
    longest straight), checkpoints (one per ~16 of road, as the thesis's "every 150
    oPoints") and ``obstacles`` (in the middle of random straights, not the first) follow.
    A draw whose cells do not make a simple loop is drawn again, so the seed alone fixes
    the track.
    """
    seed = check_int("seed", seed, low=0)
    n_cells = check_int("n_cells", n_cells, low=2)
    cell, obstacles = check_number("cell", cell, low=12), check_int("obstacles", obstacles, low=0)
    rng = np.random.default_rng(seed)
    for _ in range(200):
        cells = {(0, 0)}
        while len(cells) < n_cells:
            i, j = sorted(cells)[rng.integers(len(cells))]
            di, dj = ((1, 0), (-1, 0), (0, 1), (0, -1))[rng.integers(4)]
            cells.add((i + di, j + dj))
        corners = _cell_outline(cells)
        if corners is None:
            continue
        if rng.random() < 0.5:
            corners = corners[::-1]  # clockwise
        edges = np.roll(corners, -1, axis=0) - corners  # (K, 2), edge k leaves corner k
        lengths = cell * np.hypot(*edges.T)
        # corner k joins edge k - 1 to edge k: a radius of at most half of either
        limit = np.minimum(lengths, np.roll(lengths, 1)) / 2
        radius = np.minimum(rng.uniform(5.0, 11.0, len(corners)), limit)
        before = np.roll(edges, 1, axis=0)  # (K, 2) the edge arriving at corner k
        left = before[:, 0] * edges[:, 1] - before[:, 1] * edges[:, 0] > 0  # turning left?
        start = int(np.argmax(lengths))  # the start line in the middle of the longest edge
        order = [(start + k) % len(corners) for k in range(len(corners))]
        first = lengths[start] / 2 - radius[(start + 1) % len(corners)]
        pieces, straights, s = [("S", first)], [], 0.0
        straights.append((s, first))
        s += first
        for k in order[1:] + [start]:
            pieces.append(("L" if left[k] else "R", 90.0, float(radius[k])))
            s += np.pi / 2 * radius[k]
            rest = lengths[k] - radius[k] - radius[(k + 1) % len(corners)]
            if k == start:
                rest = lengths[k] / 2 - radius[k]
            pieces.append(("S", float(rest)))
            straights.append((s, rest))
            s += rest
        long_ones = [(a, b) for a, b in straights[1:-1] if b > 12.0]
        picked = rng.permutation(len(long_ones))[:obstacles]
        sides = rng.choice([-1.0, 1.0], size=len(picked))
        try:
            return track_from_pieces(
                f"random{seed}" if name is None else name,
                pieces,
                n_checkpoints=max(int(round(s / 16.0)) - 1, 3),
                obstacles=[
                    (long_ones[k][0] + long_ones[k][1] / 2, side) for k, side in zip(picked, sides)
                ],
            )
        except ValueError:
            continue
    raise ValueError(f"seed: expected a seed that gives a valid track in 200 draws, got {seed}")
