# expect: fails=dropout_forward,dropout_backward mistake=dropout_no_rescale
# Drops units but forgets to scale the survivors by 1 / (1 - p).
import numpy as np


class InvertedDropout:
    def __init__(self, p, seed):
        self.p = float(p)
        self.rng = np.random.default_rng(seed)
        self.mask = None

    def forward(self, X, training=True):
        if not training:
            self.mask = None
            return X
        self.mask = self.rng.random(X.shape) >= self.p
        return X * self.mask

    def backward(self, grad_out):
        return grad_out if self.mask is None else grad_out * self.mask
