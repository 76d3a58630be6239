# expect: fails=discretize mistake=top_edge
# x = high (and anything clipped to it) lands in bucket b, one past the last.
import numpy as np


def discretize(obs, low, high, buckets):
    scaled = (np.clip(obs, low, high) - low) / (high - low)
    return (scaled * buckets).astype(np.int64)
