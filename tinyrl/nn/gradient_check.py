"""Gradient checking: backprop against central finite differences.

For every parameter entry ``w``: ``dC/dw ~ (C(w + eps) - C(w - eps)) / (2 eps)``, an error
of order ``eps**2``; the cost is ``C = loss(net(X), y) + lambda R(W)``. The comparison per
array is the relative error ``||g_backprop - g_numeric|| / (||g_backprop|| + ||g_numeric||)``
(0 when both vanish). In float64 a correct backward gives about 1e-8 or less.
"""

from __future__ import annotations

import numpy as np

from tinyrl._checks import ArgumentTypeError, check_number
from tinyrl.nn import losses as losses_module
from tinyrl.nn.dropout import Dropout


def _relative_error(analytic, numeric) -> float:
    denominator = np.linalg.norm(analytic) + np.linalg.norm(numeric)
    return 0.0 if denominator == 0 else float(np.linalg.norm(analytic - numeric) / denominator)


def numerical_gradient(cost, array, eps=1e-6):
    """Central differences of ``cost()`` with respect to every entry of ``array``.

    Parameters
    ----------
    cost : callable () -> float
        Reads ``array`` (e.g. a network parameter or an input batch).
    array : ndarray of float64
        Perturbed in place one entry at a time and restored afterwards.
    eps : float

    Returns
    -------
    ndarray of the shape of ``array``

    A loop over entries: this is a test tool, not a hot path.

    >>> x = np.array([1.0, 2.0])
    >>> np.round(numerical_gradient(lambda: float(np.sum(x ** 2)), x), 6)
    array([2., 4.])
    """
    grad = np.zeros_like(array)
    for index in np.ndindex(array.shape):
        saved = array[index]
        array[index] = saved + eps
        plus = cost()
        array[index] = saved - eps
        minus = cost()
        array[index] = saved
        grad[index] = (plus - minus) / (2.0 * eps)
    return grad


_numeric_gradient = numerical_gradient  # the name tests/agents imported first


def gradcheck(net, X, y, loss="quadratic", *, eps=1e-6):
    """Relative error of backprop against numerical gradients, per parameter and input.

    Parameters
    ----------
    net : Sequential
        A float64 network. Dropout layers in training mode must have a fixed mask
        (``layer.fix_mask(mask)``) so that every forward pass sees the same network.
    X : ndarray of shape (batch, n_in)
    y : ndarray of shape (batch, n_out), or integer labels for classification losses
    loss : str or losses.Loss
    eps : float
        Finite-difference step.

    Returns
    -------
    dict of name -> float
        One relative error per parameter array (``"dense0.W"``, ...) and ``"input"`` for
        ``dC/dX`` as returned by ``net.backward``.

    Examples
    --------
    >>> from tinyrl.nn import MLP
    >>> net = MLP([3, 4, 2], activation="tanh", seed=0)
    >>> errors = gradcheck(net, np.ones((5, 3)), np.zeros((5, 2)))
    >>> max(errors.values()) < 1e-6
    True
    """
    loss = losses_module.get(loss)
    eps = check_number("eps", eps, low=0, low_open=True)
    if net.dtype != np.float64:
        raise ArgumentTypeError(f"net: expected a float64 network, got dtype {net.dtype}")
    for layer in net.layers:
        if isinstance(layer, Dropout) and layer.training and layer.p and layer.fixed_mask is None:
            raise ValueError(
                f"net: expected the same network at every forward pass, got "
                f"{layer.name} drawing a new mask each time (call "
                f"{layer.name}.fix_mask(mask) or net.eval() before gradcheck)"
            )
    X = np.array(X, dtype=np.float64)  # a copy, perturbed below

    def cost():
        return loss.value(net.forward(X), y) + net.penalty()

    grad_input = net.backward(loss.gradient(net.forward(X), y))
    analytic = {name: g.copy() for name, g in net.gradients().items()}
    errors = {
        name: _relative_error(analytic[name], numerical_gradient(cost, p, eps))
        for name, p in net.parameters().items()
    }
    errors["input"] = _relative_error(grad_input, numerical_gradient(cost, X, eps))
    return errors
