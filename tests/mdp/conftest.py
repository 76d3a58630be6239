"""An independent 4x3 room (Russell & Norvig, Fig. 17.1), built here by loops, not by tinyrl.envs.

Cells are R&N's 1-based (x, y) from the bottom left; the wall is (2, 2), the exits (4, 3) +1
and (4, 2) -1. Moves succeed with 0.8 and slip to each side with 0.1; a bump stays put. The
reward of s -a-> s' is the living reward, plus the exit reward when s' is an exit.
"""

import numpy as np
import pytest

from tinyrl.mdp import TabularMDP

CELLS = [(x, y) for y in (3, 2, 1) for x in (1, 2, 3, 4) if (x, y) != (2, 2)]
EXITS = {(4, 3): 1.0, (4, 2): -1.0}
MOVES = [(0, 1), (1, 0), (0, -1), (-1, 0)]  # up, right, down, left


def build_room(living_reward, discount=1.0):
    index = {cell: i for i, cell in enumerate(CELLS)}
    S = len(CELLS)
    P, R = np.zeros((S, 4, S)), np.zeros((S, 4, S))
    for cell, s in index.items():
        for a in range(4):
            for move, p in [(a, 0.8), ((a + 1) % 4, 0.1), ((a + 3) % 4, 0.1)]:
                target = (cell[0] + MOVES[move][0], cell[1] + MOVES[move][1])
                s2 = index.get(target, s)  # wall or outside: bump, stay
                P[s, a, s2] += p
                R[s, a, s2] = living_reward + EXITS.get(CELLS[s2], 0.0) * (s2 != s)
    terminal = np.array([cell in EXITS for cell in CELLS])
    return TabularMDP(P, R, terminal=terminal, discount=discount, state_labels=CELLS)


@pytest.fixture(scope="session")
def room():
    """``room(living_reward)`` -> the 4x3 room as a TabularMDP; state i is ``CELLS[i]``."""
    return build_room
