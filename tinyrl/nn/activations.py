"""Activation layers, each forward rule beside its backward rule.

All act elementwise on ``Z`` of shape ``(batch, n)`` except ``Softmax`` (per row). Each
caches what its derivative needs; ``backward(grad_out)`` returns ``grad_out * f'(z)``
(for ``Softmax`` the Jacobian-vector product), of shape ``(batch, n)``.
"""

from __future__ import annotations

import numpy as np

from tinyrl._checks import fail
from tinyrl.nn.layers import Layer


def sigmoid(Z):
    """``1 / (1 + exp(-z))`` as ``(1 + tanh(z/2)) / 2``: equal, and never overflows."""
    S = np.multiply(Z, 0.5)  # same shape as Z; in place below
    np.tanh(S, out=S)
    S += 1.0
    S *= 0.5
    return S


class Identity(Layer):
    """``f(z) = z``: the linear output layer (logits, Q-values)."""

    def forward(self, Z):
        return Z

    def backward(self, grad_out):
        return grad_out


class Step(Layer):
    """The perceptron's activation: 1 if ``z > 0``, else 0.

    Its derivative is 0 wherever it exists, so no gradient flows through it: the reason
    the lecture replaces it by the sigmoid ("small change in weights, small change in
    output").
    """

    def forward(self, Z):
        return (Z > 0).astype(Z.dtype)

    def backward(self, grad_out):
        return np.zeros_like(grad_out)


class Sigmoid(Layer):
    """``sigma(z) = 1 / (1 + exp(-z))``, with ``sigma'(z) = sigma(z) (1 - sigma(z))``.

    Computed as ``(1 + tanh(z/2)) / 2``, the same function, which never overflows for
    large ``|z|`` (``exp(-z)`` would for ``z < -709``). Its absolute error is ~1e-16; for
    ``log sigma`` use ``losses.binary_cross_entropy`` on the logits instead.

    >>> Sigmoid().forward(np.array([[-1000.0, 0.0, 1000.0]]))
    array([[0. , 0.5, 1. ]])
    """

    def forward(self, Z):
        self._s = sigmoid(Z)
        return self._s

    def backward(self, grad_out):
        D = 1.0 - self._s  # sigma'(z) = sigma (1 - sigma)
        D *= self._s
        D *= grad_out
        return D


class Tanh(Layer):
    """``tanh(z)``, with ``tanh'(z) = 1 - tanh(z)**2``."""

    def forward(self, Z):
        self._t = np.tanh(Z)
        return self._t

    def backward(self, grad_out):
        D = np.square(self._t)
        np.subtract(1.0, D, out=D)  # 1 - tanh^2
        D *= grad_out
        return D


class ReLU(Layer):
    """``max(0, z)``, with derivative 1 where ``z > 0`` and 0 elsewhere (0 at ``z = 0``)."""

    def forward(self, Z):
        self._out = np.maximum(Z, 0.0)
        return self._out

    def backward(self, grad_out):
        return grad_out * (self._out > 0)


class Softmax(Layer):
    """``softmax(z)_j = exp(z_j) / sum_k exp(z_k)`` per row, stabilised by ``z - max z``.

    Backward is the Jacobian-vector product ``s * (g - sum_k g_k s_k)``. To train a
    classifier prefer a linear output with ``losses.cross_entropy``, which applies the
    softmax itself and has the simpler gradient ``s - y``.

    >>> Softmax().forward(np.array([[1000.0, 1000.0]]))
    array([[0.5, 0.5]])
    """

    def forward(self, Z):
        S = Z - Z.max(axis=1, keepdims=True)  # (batch, n); exp cannot overflow
        np.exp(S, out=S)
        S /= S.sum(axis=1, keepdims=True)
        self._s = S
        return S

    def backward(self, grad_out):
        inner = np.sum(grad_out * self._s, axis=1, keepdims=True)  # (batch, 1)
        return self._s * (grad_out - inner)


ACTIVATIONS = {
    "identity": Identity,
    "linear": Identity,
    "step": Step,
    "sigmoid": Sigmoid,
    "tanh": Tanh,
    "relu": ReLU,
    "softmax": Softmax,
}


def get_activation(name: str, argument: str = "activation") -> Layer:
    """A new activation layer from its name (``"sigmoid"``, ``"relu"``, ..., any case).

    ``argument`` is the name the caller's user gave it, for the error message.
    """
    layer = ACTIVATIONS.get(name.lower()) if isinstance(name, str) else None
    if layer is None:
        fail(argument, "one of " + ", ".join(repr(k) for k in sorted(ACTIVATIONS)), name)
    return layer()
