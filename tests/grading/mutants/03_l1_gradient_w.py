# expect: fails=l1_gradient mistake=l1_gradient_w
# Uses w instead of sign(w) as the derivative of |w|.
import numpy as np


def l1_gradient(W, lam):
    return lam * W
