# expect: fails=dropout_backward mistake=dropout_fresh_mask
# backward draws a new mask instead of reusing the one from forward.
import numpy as np


class InvertedDropout:
    def __init__(self, p, seed):
        self.p = float(p)
        self.rng = np.random.default_rng(seed)
        self.training = True

    def forward(self, X, training=True):
        self.training = training
        if not training:
            return X
        keep = self.rng.random(X.shape) >= self.p
        return X * keep / (1 - self.p)

    def backward(self, grad_out):
        if not self.training:
            return grad_out
        keep = self.rng.random(grad_out.shape) >= self.p
        return grad_out * keep / (1 - self.p)
