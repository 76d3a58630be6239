# expect: fails=dropout_forward,dropout_backward,dropout_eval mistake=mutates_input
# Drops units in the caller's array: X *= mask.
_InvertedDropout = InvertedDropout


class InvertedDropout(_InvertedDropout):
    def forward(self, X, training=True):
        if not training:
            self.mask = None
            return X
        self.mask = (self.rng.random(X.shape) >= self.p) / (1.0 - self.p)
        X *= self.mask
        return X
