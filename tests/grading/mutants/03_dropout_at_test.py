# expect: fails=dropout_eval mistake=dropout_drops_at_test
# Evaluation mode ignored: units are dropped (and rescaled) at test time too.
_InvertedDropout = InvertedDropout


class InvertedDropout(_InvertedDropout):
    def forward(self, X, training=True):
        return super().forward(X, True)
