# expect: fails=lane_change_allowed mistake=into_a_tail
# Checks the cells from the front back only, so a car's tail just ahead does not count.
import numpy as np


def lane_change_allowed(grid, lane, direction):
    target = lane + direction
    if target < 0 or target > 6:
        return False
    return bool(np.all(grid[50:55, target] == SPEED_LIMIT))
