# expect: fails=dropout_forward,dropout_backward mistake=dropout_p_as_keep
# p read as the probability of keeping a unit.
_InvertedDropout = InvertedDropout


class InvertedDropout(_InvertedDropout):
    def forward(self, X, training=True):
        if not training:
            self.mask = None
            return X
        keep = self.rng.random(X.shape) < self.p
        self.mask = keep / self.p
        return X * self.mask
