# expect: fails=dropout_forward,dropout_backward,dropout_eval mistake=mutates_input
# Drops units in the caller's array: X *= mask.
_InvertedDropout = InvertedDropout


class InvertedDropout(_InvertedDropout):
    def forward(self, X, training=True):
        out = super().forward(X, training)  # draws the mask, as the solution does
        if training:
            X *= self.mask
            out = X
        return out
