# expect: fails=sample_moves mistake=argmax
# The most likely move every time: no exploration.
import numpy as np


def sample_moves(pi, seed):
    return np.argmax(pi, axis=1)
