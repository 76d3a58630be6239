"""The perceptron, the perceptron learning rule, logic gates and circuits of NAND gates.

A perceptron outputs 1 if ``w . x + b > 0`` and 0 otherwise (the step activation). With
the lecture's weights ``(-2, -2)`` and bias 3 it is a NAND gate: ``-2*1 - 2*1 + 3 = -1``
gives 0, every other input pair a positive sum and 1. NAND is universal, so circuits of
these perceptrons compute XOR and add bits.

>>> nand_perceptron().predict(GATES["NAND"][0])
array([1, 1, 1, 0])
>>> xor_circuit(GATES["XOR"][0])
array([0, 1, 1, 0])
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tinyrl._checks import check_int, check_number, fail

# Truth tables: the four inputs (a, b) in the order 00, 01, 10, 11, and each gate's output.
_INPUTS = np.array([[0, 0], [0, 1], [1, 0], [1, 1]])
GATES = {
    "AND": (_INPUTS, np.array([0, 0, 0, 1])),
    "OR": (_INPUTS, np.array([0, 1, 1, 1])),
    "NAND": (_INPUTS, np.array([1, 1, 1, 0])),
    "XOR": (_INPUTS, np.array([0, 1, 1, 0])),
}


def truth_table(gate: str):
    """``(X, y)`` of a logic gate: X of shape (4, 2) with rows 00, 01, 10, 11; y of shape (4,)."""
    if not isinstance(gate, str) or gate.upper() not in GATES:
        fail("gate", "one of " + ", ".join(repr(g) for g in sorted(GATES)), gate)
    X, y = GATES[gate.upper()]
    return X.copy(), y.copy()


@dataclass(frozen=True)
class PerceptronHistory:
    """Result of the perceptron learning rule.

    Attributes
    ----------
    converged : bool
        True if an epoch classified every sample correctly (the rule then stops).
    epochs : int
        Epochs run.
    errors : list of int
        Misclassified samples in each epoch.
    """

    converged: bool
    epochs: int
    errors: list


class Perceptron:
    """Rosenblatt's perceptron: ``output = 1 if w . x + b > 0 else 0``.

    Parameters
    ----------
    weights : array_like of shape (n_in,)
    bias : float

    Examples
    --------
    >>> Perceptron([-2, -2], 3).predict([[1, 1], [0, 1]])
    array([0, 1])
    """

    def __init__(self, weights, bias=0.0):
        self.weights = np.array(weights, dtype=float)
        if self.weights.ndim != 1 or self.weights.size == 0:
            raise ValueError(
                f"weights: expected a non-empty 1-D array, got shape {self.weights.shape}"
            )
        self.bias = float(bias)

    def weighted_sum(self, X):
        """``z = X w + b``, the evidence before the threshold.

        Parameters
        ----------
        X : array_like of shape (batch, n_in)

        Returns
        -------
        ndarray of shape (batch,)
        """
        X = np.asarray(X, dtype=float)
        if X.ndim != 2 or X.shape[1] != self.weights.size:
            raise ValueError(
                f"X: expected an array of shape (batch, {self.weights.size}), got shape {X.shape}"
            )
        return X @ self.weights + self.bias

    def predict(self, X):
        """The step of the weighted sum: ndarray of shape (batch,), ints 0 or 1."""
        return (self.weighted_sum(X) > 0).astype(int)

    def fit(self, X, y, *, epochs=100, lr=1.0):
        """The perceptron learning rule, one sample at a time:
        ``w <- w + lr (y - output) x``, ``b <- b + lr (y - output)``.

        The rule is sequential by definition (each update changes the next output), so it
        loops over samples. It converges if and only if the data are linearly separable
        (AND, OR, NAND; not XOR).

        Parameters
        ----------
        X : array_like of shape (n, n_in)
        y : array_like of shape (n,), labels 0 or 1
        epochs : int
            Maximum number of passes over the data.
        lr : float

        Returns
        -------
        PerceptronHistory
        """
        epochs = check_int("epochs", epochs, low=0)
        lr = check_number("lr", lr, low=0, low_open=True)
        X = np.asarray(X, dtype=float)
        y = np.asarray(y)
        if y.shape != (len(X),) or not np.isin(y, (0, 1)).all():
            raise ValueError(f"y: expected {len(X)} labels 0 or 1, got {y!r}")
        self.weighted_sum(X[:1])  # validates the shape of X
        errors = []
        for _ in range(epochs):
            mistakes = 0
            for x_i, y_i in zip(X, y, strict=True):
                error = y_i - int(x_i @ self.weights + self.bias > 0)
                if error:
                    self.weights += lr * error * x_i
                    self.bias += lr * error
                    mistakes += 1
            errors.append(mistakes)
            if mistakes == 0:
                return PerceptronHistory(True, len(errors), errors)
        return PerceptronHistory(False, len(errors), errors)

    def __repr__(self):
        return f"Perceptron(weights={self.weights.tolist()}, bias={self.bias})"


def nand_perceptron() -> Perceptron:
    """The lecture's NAND gate: weights (-2, -2), bias 3."""
    return Perceptron([-2.0, -2.0], 3.0)


def _nand(a, b):
    """NAND of two bit vectors of shape (batch,), computed by the NAND perceptron."""
    return nand_perceptron().predict(np.stack([a, b], axis=1))


def xor_circuit(X):
    """XOR from four NAND perceptrons: ``n = NAND(a, b)``, ``XOR = NAND(NAND(a, n), NAND(b, n))``.

    Parameters
    ----------
    X : array_like of shape (batch, 2), bits

    Returns
    -------
    ndarray of shape (batch,)
    """
    X = np.asarray(X)
    a, b = X[:, 0], X[:, 1]
    n = _nand(a, b)
    return _nand(_nand(a, n), _nand(b, n))


def half_adder(X):
    """Add two bits with NAND perceptrons: ``sum = a XOR b``, ``carry = NAND(n, n) = a AND b``.

    Parameters
    ----------
    X : array_like of shape (batch, 2), bits

    Returns
    -------
    sum, carry : ndarrays of shape (batch,)

    >>> half_adder([[1, 1], [1, 0]])
    (array([0, 1]), array([1, 0]))
    """
    X = np.asarray(X)
    n = _nand(X[:, 0], X[:, 1])
    return xor_circuit(X), _nand(n, n)
