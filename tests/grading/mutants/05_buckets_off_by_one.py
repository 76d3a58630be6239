# expect: fails=discretize mistake=buckets_off_by_one
# Scales by b - 1 instead of b: the last bucket only gets x = high.
import numpy as np


def discretize(obs, low, high, buckets):
    scaled = (np.clip(obs, low, high) - low) / (high - low)
    return np.minimum((scaled * (buckets - 1)).astype(np.int64), buckets - 1)
