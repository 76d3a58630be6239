"""The grids of the CS188 "analysis" questions, and the path an optimal policy takes.

Berkeley CS188's MDP project asks: which living reward, discount and noise make the agent
cross a narrow bridge, take the close or the distant exit, risk the cliff or go round it,
or never leave? Two maps (``ASCII`` format of :mod:`tinyrl.envs.grid_maps`):

- ``"discount"`` (DiscountGrid), 5 x 5: start ``S`` on the left, a close exit ``n`` (+1)
  and a distant exit ``d`` (+10), the bottom row a cliff of ``x`` exits (-10 each). The
  short ways to either exit run along the cliff (risky); the long ways go round by the
  top (safe)::

      .....
      .#...
      .#n#d
      S....
      xxxxx

- ``"bridge"`` (BridgeGrid), 3 x 7: a one-cell-wide bridge from ``S`` to ``d`` (+10), a
  cliff of ``x`` (-100) on both sides, and a close exit ``n`` (+1) behind the start::

      #xxxxx#
      nS....d
      #xxxxx#

Unlike CS188, an exit pays its reward on *entering* its cell (tinyrl's GridWorld has no
extra "exit" action), so the discount counts one step fewer and CS188's numbers need not
work here. **Noise** is CS188's word for the probability that a move does *not* go the
way intended (split evenly between the two perpendicular moves): ``noise = 1 - success_prob``.

:func:`optimal_path` solves a grid for one choice of the three parameters and follows the
optimal policy's *intended* moves from the start (no slips): the path the agent plans.

>>> path = optimal_path("discount", living_reward=0.0, discount=0.9, noise=0.2)
>>> path.exit, path.beside("x")
('d', False)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tinyrl._checks import check_choice, check_gamma, check_number, check_probability
from tinyrl.envs.gridworld import GridWorld

__all__ = [
    "ANALYSIS_GRIDS",
    "GridPath",
    "analysis_grid",
    "follow_policy",
    "grid_mdp",
    "optimal_path",
    "solve_grid",
]

ANALYSIS_GRIDS = {
    "discount": {
        "layout": [".....", ".#...", ".#n#d", "S....", "xxxxx"],
        "exit_rewards": {"n": 1.0, "d": 10.0, "x": -10.0},
    },
    "bridge": {
        "layout": ["#xxxxx#", "nS....d", "#xxxxx#"],
        "exit_rewards": {"n": 1.0, "d": 10.0, "x": -100.0},
    },
}


@dataclass(frozen=True)
class GridPath:
    """The cells a policy's intended moves visit from the start, and how the walk ends.

    Attributes
    ----------
    cells : tuple of (row, col)
        From the start cell to the exit (included), or to the first repeated cell.
    exit : str or None
        The map character of the exit reached (``"n"``, ``"d"``, ``"x"``), or None when the
        walk never ends (the policy goes round in a circle or bumps into a wall forever;
        also when the values diverge, then ``cells`` is the start only).
    layout : tuple of str
        The map, to look up the cells' neighbours.
    """

    cells: tuple
    exit: str | None
    layout: tuple

    def beside(self, char: str) -> bool:
        """Whether a cell of the path after the start has a ``char`` cell as a neighbour."""
        rows, cols = len(self.layout), len(self.layout[0])
        for r, c in self.cells[1:]:
            for dr, dc in ((-1, 0), (0, 1), (1, 0), (0, -1)):
                if 0 <= r + dr < rows and 0 <= c + dc < cols:
                    if self.layout[r + dr][c + dc] == char and (r + dr, c + dc) not in self.cells:
                        return True
        return False


def analysis_grid(name: str, *, living_reward: float = 0.0, noise: float = 0.2) -> GridWorld:
    """The ``GridWorld`` of one analysis grid (``"discount"`` or ``"bridge"``)."""
    check_choice("name", name, tuple(ANALYSIS_GRIDS))
    living_reward = check_number("living_reward", living_reward)
    noise = check_probability("noise", noise)
    grid = ANALYSIS_GRIDS[name]
    return GridWorld(
        grid["layout"],
        living_reward=living_reward,
        success_prob=1.0 - noise,  # the probability of the intended move
        exit_rewards=grid["exit_rewards"],
    )


def follow_policy(world: GridWorld, policy) -> GridPath:
    """Follow ``policy`` (int array of shape (S,)) from the start without slips."""
    policy = np.asarray(policy)
    state = world.state_of(world.grid.start)
    cells = [world.cell_of(state)]
    while not world.terminal[state]:
        state = int(world.move_next[state, int(policy[state])])
        cell = world.cell_of(state)
        if cell in cells:  # a circle, or a bump into a wall: the walk never ends
            return GridPath(tuple(cells), None, tuple(world.layout))
        cells.append(cell)
    row, col = cells[-1]
    return GridPath(tuple(cells), world.layout[row][col], tuple(world.layout))


def grid_mdp(name: str, *, living_reward: float, discount: float, noise: float):
    """The :class:`~tinyrl.mdp.TabularMDP` of grid ``name`` with these three parameters."""
    from tinyrl.mdp import TabularMDP

    discount = check_gamma(discount, "discount")
    mdp = analysis_grid(name, living_reward=living_reward, noise=noise).mdp()
    return TabularMDP(mdp.transitions, mdp.rewards, terminal=mdp.terminal, discount=discount)


def solve_grid(name: str, *, living_reward: float, discount: float, noise: float):
    """``(world, solution)``: grid ``name`` for these parameters, solved exactly.

    :func:`tinyrl.mdp.solve_exactly` (value iteration, then policy iteration); ties between
    equally good actions go to the first in (up, right, down, left). ``solution.diverged``
    is True when the values grow without bound (discount 1 and a living reward > 0).
    """
    from tinyrl.mdp import solve_exactly

    world = analysis_grid(name, living_reward=living_reward, noise=noise)
    mdp = grid_mdp(name, living_reward=living_reward, discount=discount, noise=noise)
    return world, solve_exactly(mdp)


def optimal_path(name: str, *, living_reward: float, discount: float, noise: float) -> GridPath:
    """The path the optimal policy of grid ``name`` plans for these three parameters.

    Solved by :func:`solve_grid`. Diverging values mean "never leave": the path is the
    start cell and ``exit`` is None. Values that neither converge nor diverge within value
    iteration's budget raise ``RuntimeError``.
    """
    world, solution = solve_grid(name, living_reward=living_reward, discount=discount, noise=noise)
    if not (solution.converged or solution.diverged):
        raise RuntimeError(f"optimal_path: no solution: {solution.message}")
    if solution.diverged:
        start = world.grid.start
        return GridPath((tuple(int(i) for i in start),), None, tuple(world.layout))
    return follow_policy(world, solution.policy)
