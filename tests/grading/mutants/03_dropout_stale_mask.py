# expect: fails=dropout_eval mistake=dropout_stale_mask
# Evaluation mode returns X but keeps the training mask, which backward then applies.
_InvertedDropout = InvertedDropout


class InvertedDropout(_InvertedDropout):
    def forward(self, X, training=True):
        if not training:
            return X
        return super().forward(X, training)
