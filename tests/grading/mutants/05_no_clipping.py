# expect: fails=discretize mistake=no_clipping
# Forgets to clip to [low, high]: out-of-range observations get out-of-range buckets.
import numpy as np


def discretize(obs, low, high, buckets):
    scaled = (obs - low) / (high - low)
    return np.minimum((scaled * buckets).astype(np.int64), buckets - 1)
