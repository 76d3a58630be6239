# expect: fails=l2_gradient mistake=l2_gradient_factor
# Differentiates lambda * sum w^2 instead of tinyrl's lambda / 2 * sum w^2.
import numpy as np


def l2_gradient(W, lam):
    return 2 * lam * W
