"""Loss functions ``C(a, y)`` of a network output ``a`` and a target ``y``.

Every loss is **summed over output units and averaged over the batch**, and has
``value(y_pred, y_true) -> float``, ``gradient(y_pred, y_true) -> dC/d(y_pred)`` and
``value_and_gradient`` (both at once, for the training loop). ``y_pred`` has shape
``(batch, n_out)``; ``y_true`` has the same shape, or, for the classification losses, is a
vector of integer labels of shape ``(batch,)``.

The losses whose names say "logits" (``cross_entropy``, ``binary_cross_entropy``) take the
output of a *linear* last layer and apply the softmax or sigmoid themselves, stably.

Use a module-level instance (``losses.quadratic``) or a class (``losses.Huber(delta=2.0)``);
``losses.get("quadratic")`` accepts either or a name.
"""

from __future__ import annotations

import numpy as np

from tinyrl._checks import check_number, fail
from tinyrl.nn.activations import sigmoid
from tinyrl.nn.data import one_hot


class Loss:
    """Base class: subclasses implement ``value_and_gradient``."""

    name = "loss"
    classification = False  # integer labels allowed as y_true

    def value(self, y_pred, y_true) -> float:
        """The batch-mean loss (a float)."""
        return self.value_and_gradient(y_pred, y_true)[0]

    def gradient(self, y_pred, y_true):
        """``dC/d(y_pred)``, an ndarray of shape (batch, n_out)."""
        return self.value_and_gradient(y_pred, y_true)[1]

    __call__ = value

    def _targets(self, y_pred, y_true):
        """Check shapes; integer labels become one-hot rows for classification losses."""
        y_pred = np.asarray(y_pred)
        y_true = np.asarray(y_true)
        if y_pred.ndim != 2:
            raise ValueError(
                f"y_pred: expected an array of shape (batch, n_out), got shape {y_pred.shape}"
            )
        if self.classification and y_true.ndim == 1 and y_true.shape[0] == y_pred.shape[0]:
            y_true = one_hot(y_true, y_pred.shape[1])
        if y_true.shape != y_pred.shape:
            labels = " (or integer labels of shape (batch,))" if self.classification else ""
            raise ValueError(
                f"y_true: expected shape {y_pred.shape} like y_pred{labels} for "
                f"loss {self.name!r}, got shape {y_true.shape}"
            )
        return y_pred, y_true

    def __repr__(self):
        return f"losses.{type(self).__name__}()"


class Quadratic(Loss):
    """The lecture's squared error ``C = 1/(2n) sum_x ||y(x) - a(x)||^2``.

    The factor 1/2 (Nielsen's convention) cancels the 2 of the derivative:
    ``dC/da = (a - y) / n``, with ``n`` the batch size.
    """

    name = "quadratic"
    classification = True  # the lecture trains it on one-hot digits

    def value_and_gradient(self, y_pred, y_true):
        a, y = self._targets(y_pred, y_true)
        diff = a - y  # (batch, n_out)
        n = len(a)
        return 0.5 * float(np.vdot(diff, diff)) / n, diff / n


class CrossEntropy(Loss):
    """Softmax cross-entropy on logits ``z``: ``C = -1/n sum_x sum_j y_j log softmax(z)_j``.

    ``log softmax(z) = z - logsumexp(z)`` with the log-sum-exp shifted by ``max z`` (no
    overflow); the gradient is ``(softmax(z) - y) / n``.
    """

    name = "cross_entropy"
    classification = True

    def value_and_gradient(self, y_pred, y_true):
        z, y = self._targets(y_pred, y_true)
        shifted = z - z.max(axis=1, keepdims=True)  # (batch, n_out), max is 0
        exp = np.exp(shifted)
        total = exp.sum(axis=1, keepdims=True)  # (batch, 1)
        log_softmax = shifted - np.log(total)
        n = len(z)
        value = -float(np.vdot(y, log_softmax)) / n
        return value, (exp / total - y) / n


class BinaryCrossEntropy(Loss):
    """Sigmoid binary cross-entropy on logits, per output unit:
    ``C = -1/n sum [y log sigma(z) + (1 - y) log(1 - sigma(z))]
        = 1/n sum [log(1 + e^z) - y z]`` (``np.logaddexp(0, z)``: no overflow),
    with gradient ``(sigma(z) - y) / n``. Targets ``y`` lie in [0, 1].
    """

    name = "binary_cross_entropy"

    def value_and_gradient(self, y_pred, y_true):
        z, y = self._targets(y_pred, y_true)
        n = len(z)
        value = float(np.sum(np.logaddexp(0.0, z) - y * z)) / n
        return value, (sigmoid(z) - y) / n


class Huber(Loss):
    """Huber loss per unit, ``r = a - y``: ``r^2 / 2`` if ``|r| <= delta`` else
    ``delta (|r| - delta/2)``; quadratic near 0, linear beyond ``delta`` (DQN's choice).
    Gradient ``clip(r, -delta, delta) / n``.
    """

    name = "huber"

    def __init__(self, delta=1.0):
        self.delta = check_number("delta", delta, low=0, low_open=True)

    def value_and_gradient(self, y_pred, y_true):
        a, y = self._targets(y_pred, y_true)
        r = a - y  # (batch, n_out)
        abs_r = np.abs(r)
        per_unit = np.where(
            abs_r <= self.delta, 0.5 * r * r, self.delta * (abs_r - 0.5 * self.delta)
        )
        n = len(a)
        return float(per_unit.sum()) / n, np.clip(r, -self.delta, self.delta) / n

    def __repr__(self):
        return f"losses.Huber(delta={self.delta})"


quadratic = Quadratic()
cross_entropy = CrossEntropy()
binary_cross_entropy = BinaryCrossEntropy()
huber = Huber()

_BY_NAME = {loss.name: loss for loss in (quadratic, cross_entropy, binary_cross_entropy, huber)}
_BY_NAME.update(mse=quadratic, squared_error=quadratic)


def get(loss) -> Loss:
    """A loss from a ``Loss`` instance or a name (``"quadratic"``, ``"cross_entropy"``, ...)."""
    if isinstance(loss, Loss):
        return loss
    if isinstance(loss, type) and issubclass(loss, Loss):
        return loss()
    found = _BY_NAME.get(loss.lower()) if isinstance(loss, str) else None
    if found is None:
        fail(
            "loss", "a losses.Loss or one of " + ", ".join(repr(k) for k in sorted(_BY_NAME)), loss
        )
    return found
