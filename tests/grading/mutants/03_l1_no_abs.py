# expect: fails=l1_penalty mistake=l1_no_abs
# Sums the signed weights: negative weights lower the penalty.
import numpy as np


def l1_penalty(W, lam):
    return float(lam * np.sum(W))
