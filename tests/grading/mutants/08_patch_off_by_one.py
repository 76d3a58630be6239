# expect: fails=observation_patch mistake=patch_off_by_one
# The rows start one cell too far back: patches ahead miss the row just above the front.
import numpy as np


def observation_patch(grid, lane, lanes_side, patches_ahead, patches_behind):
    rows = grid[51 - patches_ahead : 51 + patches_behind]
    rows = np.concatenate([rows, grid[-1:]])[: patches_ahead + patches_behind]
    padded = np.pad(rows, ((0, 0), (3, 3)))
    return padded[:, lane + 3 - lanes_side : lane + 3 + lanes_side + 1]
