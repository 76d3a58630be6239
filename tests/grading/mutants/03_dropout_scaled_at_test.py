# expect: fails=dropout_eval mistake=dropout_scaled_at_test
# The solution's inverted dropout in training, but evaluation mode scales by (1 - p) too.
_InvertedDropout = InvertedDropout  # the solution's class, defined above


class InvertedDropout(_InvertedDropout):
    def forward(self, X, training=True):
        out = super().forward(X, training)
        return out if training else out * (1 - self.p)
