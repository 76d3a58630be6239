"""Exercise 03, regularisation: inverted dropout (forward, backward, evaluation), L1 and L2.

The student writes ``InvertedDropout`` (a class with ``forward(X, training=True)`` and
``backward(grad_out)``, drawing its mask as ``self.rng.random(X.shape) >= p`` from
``np.random.default_rng(seed)``) and the four functions ``l1_penalty``, ``l1_gradient``,
``l2_penalty``, ``l2_gradient``. The references are tinyrl's own: :class:`tinyrl.nn.Dropout`
and the ``l1``/``l2`` penalties of :class:`tinyrl.nn.Dense`, whose convention is
``lambda * sum|W|`` and ``lambda / 2 * sum W**2`` (gradients ``lambda sign(W)`` and
``lambda W``).
"""

import numpy as np

from tinyrl.grading.spec import Check, Exercise, Mistake
from tinyrl.nn import Dense, Dropout


# -- drivers: run in the student's process with the student's class as ``cls`` ------------
def dropout_train(cls, X, p, seed):
    """A training-mode forward pass of a fresh layer."""
    return cls(p, seed).forward(X)


def dropout_backward(cls, X, grad_out, p, seed):
    """Forward in training mode, then backward: the gradient must reuse forward's mask."""
    layer = cls(p, seed)
    layer.forward(X)
    return layer.backward(grad_out)


def dropout_eval(cls, X, p, seed):
    """A forward pass in evaluation mode after one in training mode, and the backward pass
    after it (no mask then: the gradient passes unchanged)."""
    layer = cls(p, seed)
    layer.forward(X)
    return layer.forward(X, training=False), layer.backward(np.ones_like(X))


# -- the reference: tinyrl.nn.Dropout behind the exercise's interface ----------------------
class ReferenceDropout:
    """:class:`tinyrl.nn.Dropout` with the exercise's ``forward(X, training)`` signature."""

    def __init__(self, p, seed):
        self.layer = Dropout(p, seed=seed)

    def forward(self, X, training=True):
        self.layer.training = training
        return self.layer.forward(X)

    def backward(self, grad_out):
        return self.layer.backward(grad_out)


# -- known mistakes ------------------------------------------------------------------------
class NoRescale(ReferenceDropout):
    """Drops units but forgets the 1 / (1 - p) of inverted dropout."""

    def forward(self, X, training=True):
        return super().forward(X, training) * ((1 - self.layer.p) if training else 1.0)

    def backward(self, grad_out):
        return super().backward(grad_out) * (1 - self.layer.p)


class ScaledAtTest(ReferenceDropout):
    """Right in training, but also scales by (1 - p) in evaluation (the non-inverted habit)."""

    def forward(self, X, training=True):
        return super().forward(X, training) * (1.0 if training else 1 - self.layer.p)


class DropsAtTest(ReferenceDropout):
    """Ignores evaluation mode: drops (and rescales) units at test time too."""

    def forward(self, X, training=True):
        return super().forward(X, True)


class StaleMask(ReferenceDropout):
    """Evaluation mode returns X but keeps the training mask, which backward then uses."""

    def forward(self, X, training=True):
        return X if not training else super().forward(X, True)


class KeepProbability(ReferenceDropout):
    """Reads p as the probability of keeping a unit: ``keep = rng.random(shape) < p``
    (``also``: ``>= 1 - p``), survivors scaled by 1 / p."""

    draw = staticmethod(lambda u, p: u < p)

    def forward(self, X, training=True):
        if not training:
            self.layer._mask = None
            return X
        keep = self.draw(self.layer.rng.random(X.shape), self.layer.p)
        self.layer._mask = keep / self.layer.p
        return X * self.layer._mask


class KeepProbabilityAbove(KeepProbability):
    draw = staticmethod(lambda u, p: u >= 1 - p)


class FreshMask(ReferenceDropout):
    """Backward draws a new mask instead of reusing the one of the forward pass."""

    def backward(self, grad_out):
        self.layer.forward(np.ones_like(grad_out))  # draws (and keeps) a new mask
        return super().backward(grad_out)


NO_RESCALE = Mistake(
    "dropout_no_rescale",
    impl=NoRescale,
    message="the kept units are not scaled by 1/(1-p): that is dropout "
    "without the rescaling of inverted dropout",
)
SCALED_AT_TEST = Mistake(
    "dropout_scaled_at_test",
    impl=ScaledAtTest,
    message="in evaluation mode your layer scales its input by (1-p); "
    "inverted dropout rescales during training only, so at test "
    "time it must return X unchanged",
)
DROPS_AT_TEST = Mistake(
    "dropout_drops_at_test",
    impl=DropsAtTest,
    message="in evaluation mode (training=False) your layer still drops "
    "units: at test time every unit is on and X comes back "
    "unchanged",
)
STALE_MASK = Mistake(
    "dropout_stale_mask",
    impl=StaleMask,
    message="after an evaluation-mode pass your layer keeps the training "
    "mask, so backward still drops units: set self.mask = None in "
    "evaluation mode (the docstring's mask attribute)",
)
P_AS_KEEP = Mistake(
    "dropout_p_as_keep",
    impl=KeepProbability,
    also=(KeepProbabilityAbove,),
    message="p was read as the probability of keeping a unit; p is the "
    "probability of dropping it: keep = self.rng.random(X.shape) >= "
    "p, survivors scaled by 1 / (1 - p)",
)
FRESH_MASK = Mistake(
    "dropout_fresh_mask",
    impl=FreshMask,
    message="backward drops other units than forward did, as if it drew a "
    "fresh mask; reuse the mask of the forward pass",
)


def _dropout_inputs(rng):
    X = rng.normal(size=(int(rng.integers(3, 7)), int(rng.integers(4, 9))))  # (batch, n)
    # p != 0.5: there "drop with p" and "keep with p" would draw the same mask
    return X, float(rng.choice([0.2, 0.25, 0.3, 0.4])), int(rng.integers(2**31))


def _backward_inputs(rng):
    X, p, seed = _dropout_inputs(rng)
    return X, rng.normal(size=X.shape), p, seed


# -- penalties -----------------------------------------------------------------------------
def _dense(W, **penalty):
    layer = Dense(*W.shape, **penalty)
    layer.W[...] = W
    return layer


def _penalty_gradient(W, **penalty):
    """dW of a Dense layer whose data gradient is zero: the penalty's gradient alone."""
    layer = _dense(W, **penalty)
    layer.forward(np.zeros((1, W.shape[0])))
    layer.backward(np.zeros((1, W.shape[1])), input_grad=False)
    return layer.dW.copy()


def ref_l1_penalty(W, lam):
    return _dense(W, l1=lam).penalty()


def ref_l2_penalty(W, lam):
    return _dense(W, l2=lam).penalty()


def ref_l1_gradient(W, lam):
    return _penalty_gradient(W, l1=lam)


def ref_l2_gradient(W, lam):
    return _penalty_gradient(W, l2=lam)


def _weights_inputs(rng):
    W = rng.normal(size=(int(rng.integers(2, 6)), int(rng.integers(2, 6))))  # (n_in, n_out)
    W[0, 0] = 0.0  # sign(0) = 0: no pull on a zero weight
    W[-1, -1] = -abs(W[-1, -1]) - 0.1  # a negative weight: |w| != w
    return W, float(rng.uniform(0.05, 1.0))


L1_NO_ABS = Mistake(
    "l1_no_abs",
    impl=lambda W, lam: lam * W.sum(),
    message="your L1 penalty sums the signed weights; it is lambda * sum |w|",
)
L2_NO_HALF = Mistake(
    "l2_penalty_no_half",
    impl=lambda W, lam: lam * np.sum(W * W),
    message="your L2 penalty is lambda * sum w^2; tinyrl's convention (see "
    "tinyrl.nn.Dense) is lambda/2 * sum w^2",
)
L1_MATRIX_NORM = Mistake(
    "l1_matrix_norm",
    impl=lambda W, lam: lam * np.linalg.norm(W, 1),
    message="np.linalg.norm(W, 1) of a matrix is its largest column sum "
    "of |w|, not the sum of all |w|: use np.abs(W).sum()",
)
L1_MEAN = Mistake(
    "l1_mean",
    impl=lambda W, lam: lam * np.abs(W).mean(),
    message="your L1 penalty averages |w|; it is the sum, lambda * sum |w|",
)
L1_NO_LAMBDA = Mistake(
    "l1_no_lambda",
    impl=lambda W, lam: np.abs(W).sum(),
    message="the strength lambda (lam) was left out: lambda * sum |w|",
)
L2_NO_LAMBDA = Mistake(
    "l2_no_lambda",
    impl=lambda W, lam: 0.5 * np.sum(W * W),
    message="the strength lambda (lam) was left out: lambda/2 * sum w^2",
)
L2_NORM = Mistake(
    "l2_norm_not_squared",
    impl=lambda W, lam: 0.5 * lam * np.linalg.norm(W),
    message="np.linalg.norm(W) is the square root of sum w^2: the penalty is "
    "lambda/2 * sum w^2, the norm squared",
)
L2_SQUARE_OF_SUM = Mistake(
    "l2_square_of_sum",
    impl=lambda W, lam: 0.5 * lam * np.sum(W) ** 2,
    message="your L2 penalty squares the sum of the weights, "
    "(sum w)^2; it is the sum of their squares, sum w^2",
)
L1_GRADIENT_AT_ZERO = Mistake(
    "l1_gradient_at_zero",
    impl=lambda W, lam: lam * np.where(W >= 0, 1.0, -1.0),
    also=(lambda W, lam: lam * np.where(W > 0, 1.0, -1.0),),
    message="your L1 gradient is +-lambda at a weight that is exactly 0; it is lambda * "
    "sign(w), and sign(0) = 0 (np.sign)",
)
L1_GRADIENT_NAN = Mistake(
    "l1_gradient_nan_at_zero",
    impl=lambda W, lam: lam * W / np.abs(W),
    message="w / |w| is sign(w) except at w = 0, where it is 0 / 0 = NaN: use np.sign(W)",
)
L1_GRADIENT_NO_LAMBDA = Mistake(
    "l1_gradient_no_lambda",
    impl=lambda W, lam: np.sign(W),
    message="the strength lambda (lam) was left out: the gradient is lambda * sign(w)",
)
L2_GRADIENT_HALF = Mistake(
    "l2_gradient_half",
    impl=lambda W, lam: lam * W / 2,
    message="your L2 gradient is lambda * w / 2: the derivative of "
    "lambda/2 * w^2 is lambda * w (the 2 of the square cancels "
    "the 1/2)",
)
L2_GRADIENT_NO_LAMBDA = Mistake(
    "l2_gradient_no_lambda",
    impl=lambda W, lam: W.copy(),
    message="the strength lambda (lam) was left out: the gradient is lambda * w",
)
L1_GRADIENT_W = Mistake(
    "l1_gradient_w",
    impl=lambda W, lam: lam * W,
    message="your L1 gradient is lambda * w; the derivative of |w| is "
    "sign(w), so the gradient is lambda * sign(w)",
)
L2_GRADIENT_FACTOR = Mistake(
    "l2_gradient_factor",
    impl=lambda W, lam: 2 * lam * W,
    message="your L2 gradient is 2 * lambda * w: the penalty is "
    "lambda/2 * sum w^2, whose gradient is lambda * w",
)

EXERCISE = Exercise(
    id="03",
    title="Regularisation: inverted dropout, L1 and L2",
    references=("tinyrl.nn",),
    checks=(
        Check(
            "dropout_forward",
            "InvertedDropout",
            2,
            _dropout_inputs,
            ReferenceDropout,
            description="training-mode forward: seeded mask, survivors scaled by 1/(1-p)",
            call=dropout_train,
            mistakes=(NO_RESCALE, P_AS_KEEP),
            template="InvertedDropout(p, seed).forward(X)",
        ),
        Check(
            "dropout_backward",
            "InvertedDropout",
            2,
            _backward_inputs,
            ReferenceDropout,
            description="backward reuses forward's mask and scale",
            call=dropout_backward,
            mistakes=(FRESH_MASK, NO_RESCALE, P_AS_KEEP),
            template="layer = InvertedDropout(p, seed)\nlayer.forward(X)\nlayer.backward(grad_out)",
        ),
        Check(
            "dropout_eval",
            "InvertedDropout",
            1,
            _dropout_inputs,
            ReferenceDropout,
            description="evaluation mode is the identity, and leaves no mask behind",
            call=dropout_eval,
            mistakes=(SCALED_AT_TEST, DROPS_AT_TEST, STALE_MASK),
            template="layer = InvertedDropout(p, seed)\nlayer.forward(X)\n"
            "layer.forward(X, training=False), layer.backward(np.ones_like(X))",
        ),
        Check(
            "l1_penalty",
            "l1_penalty",
            1,
            _weights_inputs,
            ref_l1_penalty,
            description="lambda * sum |W|",
            mistakes=(L1_NO_ABS, L1_MATRIX_NORM, L1_MEAN, L1_NO_LAMBDA),
        ),
        Check(
            "l1_gradient",
            "l1_gradient",
            1,
            _weights_inputs,
            ref_l1_gradient,
            description="lambda * sign(W), 0 at a zero weight",
            mistakes=(L1_GRADIENT_W, L1_GRADIENT_AT_ZERO, L1_GRADIENT_NAN, L1_GRADIENT_NO_LAMBDA),
        ),
        Check(
            "l2_penalty",
            "l2_penalty",
            1,
            _weights_inputs,
            ref_l2_penalty,
            description="lambda / 2 * sum W^2",
            mistakes=(L2_NO_HALF, L2_NO_LAMBDA, L2_NORM, L2_SQUARE_OF_SUM),
        ),
        Check(
            "l2_gradient",
            "l2_gradient",
            1,
            _weights_inputs,
            ref_l2_gradient,
            description="lambda * W",
            mistakes=(L2_GRADIENT_FACTOR, L2_GRADIENT_HALF, L2_GRADIENT_NO_LAMBDA),
        ),
    ),
)
