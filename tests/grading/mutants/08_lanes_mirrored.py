# expect: fails=observation_patch mistake=lanes_mirrored
# The lanes come out right to left.
import numpy as np


def observation_patch(grid, lane, lanes_side, patches_ahead, patches_behind):
    rows = grid[50 - patches_ahead : 50 + patches_behind]
    padded = np.pad(rows, ((0, 0), (3, 3)))
    return padded[:, lane + 3 - lanes_side : lane + 3 + lanes_side + 1][:, ::-1]
