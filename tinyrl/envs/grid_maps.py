"""ASCII maps for :class:`tinyrl.envs.GridWorld`: the format, the parser and the named layouts.

A map is a list of equally long strings, the top row first, one character per cell:

=====  ==================================================================================
``S``  the start cell (exactly one)
``.``  a free cell
``#``  a wall: not a state; moving into it (or off the grid) leaves the agent in place
``C``  a cliff cell (Sutton & Barto example 6.6): entering it gives ``cliff_reward``
       and puts the agent back on ``S``; not a state
``+``  terminal cell with exit reward +1
``-``  terminal cell with exit reward -1
``G``  terminal goal cell with exit reward 0
=====  ==================================================================================

More terminal characters can be given with their rewards, e.g.
``GridWorld(layout=["S.T"], exit_rewards={"T": 10.0})``.

Named layouts (``layout="4x3"``):

- ``"4x3"``: the lecture's robot in a room (Russell & Norvig, Fig. 17.1): start bottom
  left, +1 top right, -1 just below it, a wall at (x, y) = (2, 2) in R&N's 1-based
  coordinates (row 1, column 1 here); living reward -0.04; moves succeed with p = 0.8.
- ``"cliff"``: cliff walking (Sutton & Barto, Example 6.6): 4 x 12, start bottom left,
  goal bottom right, the ten cells between them are the cliff; reward -1 per step, -100
  for falling; deterministic moves (p = 1).

>>> grid = parse_map(LAYOUTS["4x3"]["layout"])
>>> grid.shape, grid.start, bool(grid.is_wall[1, 1]), float(grid.exit_reward[1, 3])
((3, 4), (2, 0), True, -1.0)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tinyrl._checks import check_int, fail

__all__ = ["GridMap", "parse_map", "LAYOUTS", "DEFAULT_EXIT_REWARDS", "open_grid_layout"]

DEFAULT_EXIT_REWARDS = {"+": 1.0, "-": -1.0, "G": 0.0}
BASIC_CELLS = "S.#C"

LAYOUTS = {
    "4x3": {"layout": ["...+", ".#.-", "S..."], "living_reward": -0.04, "success_prob": 0.8},
    "cliff": {
        "layout": ["............", "............", "............", "SCCCCCCCCCCG"],
        "living_reward": -1.0,
        "success_prob": 1.0,
        "cliff_reward": -100.0,
    },
}


@dataclass(frozen=True)
class GridMap:
    """A parsed map. All masks are ``ndarray of shape (rows, cols)``.

    Attributes
    ----------
    chars : ndarray of str, shape (rows, cols)
    is_wall, is_cliff, is_terminal : ndarray of bool
    exit_reward : ndarray of float64
        The exit reward of each terminal cell, 0 elsewhere.
    start : tuple of int
        (row, col) of ``S``.
    """

    chars: np.ndarray
    is_wall: np.ndarray
    is_cliff: np.ndarray
    is_terminal: np.ndarray
    exit_reward: np.ndarray
    start: tuple

    @property
    def shape(self) -> tuple:
        return self.chars.shape


def parse_map(layout, exit_rewards=None) -> GridMap:
    """Parse an ASCII map (see the module docstring) into a :class:`GridMap`.

    Parameters
    ----------
    layout : list of str
        The rows, top first, all of the same length.
    exit_rewards : dict of str to float, optional
        Terminal characters and their exit rewards; added to (and overriding)
        ``DEFAULT_EXIT_REWARDS``.

    Raises
    ------
    ValueError
        For an empty map, ragged rows, an unknown character, or not exactly one ``S``;
        the message names the row and column.
    """
    rewards = {**DEFAULT_EXIT_REWARDS, **(exit_rewards or {})}
    for char in rewards:
        if not isinstance(char, str) or len(char) != 1 or char in BASIC_CELLS:
            fail(
                "exit_rewards", f"keys that are single characters other than {BASIC_CELLS!r}", char
            )
    if isinstance(layout, str) or not len(layout) or not all(isinstance(r, str) for r in layout):
        fail("layout", "a layout name or a non-empty list of strings", layout)
    width = len(layout[0])
    for i, row in enumerate(layout):
        if len(row) != width or width == 0:
            raise ValueError(
                f"GridWorld: ragged map: row {i} has {len(row)} characters, "
                f"row 0 has {width} (all rows need the same non-zero length)"
            )
    chars = np.array(layout).view("<U1").reshape(len(layout), width)  # (rows, cols)
    codes = chars.view(np.uint32)  # code points: fast comparisons on big maps
    terminal_codes = np.array([ord(c) for c in rewards], dtype=np.uint32)
    known = np.isin(codes, np.array([ord(c) for c in BASIC_CELLS], dtype=np.uint32)) | np.isin(
        codes, terminal_codes
    )
    if not known.all():
        i, j = np.argwhere(~known)[0]
        raise ValueError(
            f"GridWorld: unknown character {str(chars[i, j])!r} at row {i}, column "
            f"{j}; expected one of {BASIC_CELLS + ''.join(rewards)!r}"
        )
    starts = np.argwhere(codes == ord("S"))
    if len(starts) != 1:
        where = [tuple(int(v) for v in s) for s in starts]
        raise ValueError(
            f"GridWorld: the map needs exactly one start 'S', found {len(starts)}"
            + (f" at (row, column) {where}" if where else "")
        )
    exit_reward = np.zeros(chars.shape)
    for char, value in rewards.items():  # a few characters, not a loop over cells
        exit_reward[codes == ord(char)] = value
    return GridMap(
        chars=chars,
        is_wall=codes == ord("#"),
        is_cliff=codes == ord("C"),
        is_terminal=np.isin(codes, terminal_codes),
        exit_reward=exit_reward,
        start=tuple(int(v) for v in starts[0]),
    )


def open_grid_layout(n: int, m: int | None = None) -> list:
    """An open ``n x m`` map: start bottom left, a +1 exit top right, no walls.

    >>> open_grid_layout(3)
    ['..+', '...', 'S..']
    """
    n = check_int("n", n, low=1)
    m = n if m is None else check_int("m", m, low=1)
    if n * m < 2:
        fail("n, m", "sizes with at least 2 cells", (n, m))
    if n == 1:
        return ["S" + "." * (m - 2) + "+"]
    return ["." * (m - 1) + "+"] + ["." * m] * (n - 2) + ["S" + "." * (m - 1)]
