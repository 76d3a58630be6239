# expect: fails=l2_penalty mistake=l2_penalty_no_half
# Leaves out the 1/2 of tinyrl's L2 convention.
import numpy as np


def l2_penalty(W, lam):
    return float(lam * np.sum(W**2))
