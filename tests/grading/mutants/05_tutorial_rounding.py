# expect: fails=discretize mistake=tutorial_rounding
# The GameDev Academy tutorial's rule: round((b - 1) * scaling).
import numpy as np


def discretize(obs, low, high, buckets):
    scaled = (np.clip(obs, low, high) - low) / (high - low)
    return np.rint(scaled * (buckets - 1)).astype(np.int64)
