"""A speed-up of the tabular agents: a schedule read from a table of its values.

:class:`~tinyrl.agents.tabular.TabularAgent` evaluates its alpha and epsilon schedules at
every step; ``ScheduleLookup(schedule)(t)`` gives ``schedule(t)`` (to the last bit or two)
from precomputed values. ``tests/agents/test_tabular.py`` holds it to the schedule.
"""

from __future__ import annotations

import numpy as np

__all__ = ["ScheduleLookup"]


class ScheduleLookup:
    """schedule(t) for whole t >= 0, read from precomputed values.

    An agent evaluates its schedules at every step; an array lookup is ~20x cheaper than
    calling the schedule on a scalar (the values agree to the last bit or two). The table
    doubles as t grows, up to ``MAX_TABLE`` values (8 MB); beyond that a window of values
    moves forward with t, so memory stays bounded however long the run.
    """

    MAX_TABLE, WINDOW = 2**20, 4096

    def __init__(self, schedule):
        self.schedule = schedule
        self.table = schedule(np.arange(1024.0))  # (size,) values at t = 0, 1, ...
        self.window_start, self.window = 0, self.table[:0]

    def __call__(self, t: int) -> float:
        if t < self.table.size:
            return float(self.table[t])
        if t < self.MAX_TABLE:
            self.table = self.schedule(np.arange(float(min(2 * t + 2, self.MAX_TABLE))))
            return float(self.table[t])
        if not self.window_start <= t < self.window_start + self.window.size:
            self.window_start = t
            self.window = self.schedule(np.arange(t, t + float(self.WINDOW)))
        return float(self.window[t - self.window_start])
