"""Exercise 01, perceptrons: the output rule, the learning rule, circuits of NAND gates.

Student functions (``solutions/01_perceptrons.ipynb``):

- ``perceptron_output(X, w, b)``: ``1 if w . x + b > 0 else 0`` per row;
- ``perceptron_update(w, b, x, y, lr)``: one step of ``w <- w + lr (y - output) x``,
  ``b <- b + lr (y - output)``;
- ``nand(X)``: the lecture's NAND perceptron (weights -2, -2, bias 3);
- ``xor(X)`` and ``half_adder(X)``: built from ``nand``.

References are tinyrl's own (:mod:`tinyrl.nn.perceptron`). Weights and biases are small
integers so that ``w . x + b = 0`` happens exactly: that is where ``>`` and ``>=`` differ.
"""
import numpy as np

from tinyrl.grading.spec import Check, Exercise, Mistake
from tinyrl.nn import Perceptron, half_adder, nand_perceptron, truth_table, xor_circuit


# -- perceptron_output ---------------------------------------------------------------------
def _output_inputs(rng):
    """X of shape (8, 3) bits with a zero row and a row exactly on the threshold."""
    w = rng.choice([-3.0, -2.0, -1.0, 1.0, 2.0, 3.0], size=3)
    X = rng.integers(0, 2, size=(8, 3)).astype(float)
    X[0] = 0.0                                        # z = b: catches a missing bias
    X[1] = [1.0, 1.0, 0.0] if w[0] + w[1] != 0 else [1.0, 0.0, 0.0]
    b = -float(X[1] @ w)                              # z = 0 on row 1: catches ">="
    return X[rng.permutation(8)], w, b


def _step(z):
    return (z > 0).astype(int)


OUTPUT = Check(
    "perceptron_output", "perceptron_output", 2, _output_inputs,
    lambda X, w, b: Perceptron(w, b).predict(X),
    description="step(X w + b), shape (batch,)",
    mistakes=(
        Mistake("fires_at_zero", "the step fires at w.x + b = 0; the perceptron outputs 1 "
                "only when w.x + b > 0", lambda X, w, b: (X @ w + b >= 0).astype(int)),
        Mistake("no_bias", "the bias b was left out of the weighted sum",
                lambda X, w, b: _step(X @ w)),
        Mistake("no_step", "the weighted sum w.x + b without the step to 0/1",
                lambda X, w, b: X @ w + b),
        Mistake("plus_minus_one", "the output is -1/+1; the perceptron outputs 0 or 1",
                lambda X, w, b: np.where(X @ w + b > 0, 1, -1)),
    ))


# -- perceptron_update ---------------------------------------------------------------------
def _update_inputs(rng, misclassified=True):
    w = rng.integers(-3, 4, size=3).astype(float)
    b = float(rng.integers(-3, 4))
    x = rng.integers(0, 2, size=3).astype(float)
    x[0] = 1.0                                        # a non-zero input moves the weights
    output = int(x @ w + b > 0)
    y = 1 - output if misclassified else output
    lr = float(rng.choice([0.1, 0.25, 0.5]))
    return w, b, x, y, lr


def _rule(w, b, x, y, lr):
    """tinyrl's rule: one epoch of Perceptron.fit on the one sample is one update."""
    p = Perceptron(w, b)
    p.fit(x[None, :], [y], epochs=1, lr=lr)
    return p.weights, p.bias


def _error(w, b, x, y):
    return y - int(x @ w + b > 0)


UPDATE = Check(
    "perceptron_update", "perceptron_update", 2, _update_inputs, _rule, cases=4,
    description="one step of the rule on a misclassified sample",
    mistakes=(
        Mistake("wrong_sign", "the update has the wrong sign: w <- w + lr (y - output) x",
                lambda w, b, x, y, lr: (w - lr * _error(w, b, x, y) * x,
                                        b - lr * _error(w, b, x, y))),
        Mistake("bias_not_updated", "the bias was not updated: b <- b + lr (y - output)",
                lambda w, b, x, y, lr: (w + lr * _error(w, b, x, y) * x, b)),
        Mistake("no_learning_rate", "the learning rate lr was left out",
                lambda w, b, x, y, lr: (w + _error(w, b, x, y) * x, b + _error(w, b, x, y))),
        Mistake("error_from_sum", "the error uses w.x + b instead of the perceptron's 0/1 "
                "output (that is the delta rule, not the perceptron rule)",
                lambda w, b, x, y, lr: (w + lr * (y - (x @ w + b)) * x,
                                        b + lr * (y - (x @ w + b)))),
    ))


def _no_change_inputs(rng):
    return _update_inputs(rng, misclassified=False)


NO_CHANGE = Check(
    "perceptron_update_correct", "perceptron_update", 1, _no_change_inputs, _rule,
    description="no change when the sample is already classified right",
    mistakes=(
        Mistake("always_updates", "the weights change although the output was already "
                "right: the rule moves them by lr (y - output) x, which is 0 then",
                lambda w, b, x, y, lr: (w + lr * (2 * y - 1) * x, b + lr * (2 * y - 1))),
    ))


# -- NAND and circuits ---------------------------------------------------------------------
def _gate_inputs(rng):
    """The four input pairs three times each, shuffled: X of shape (12, 2)."""
    X, _ = truth_table("NAND")
    return (X[rng.permutation(np.repeat(np.arange(4), 3))],)


def _gate(name):
    """The gate as a lookup in its truth table, whose rows are 00, 01, 10, 11."""
    outputs = truth_table(name)[1]
    return lambda X: outputs[2 * np.asarray(X, dtype=int)[:, 0] + np.asarray(X, dtype=int)[:, 1]]


def _xnor(X):
    return 1 - xor_circuit(X)


NAND = Check(
    "nand", "nand", 1, _gate_inputs, lambda X: nand_perceptron().predict(X), hidden=False,
    description="the NAND perceptron: w = (-2, -2), b = 3",
    mistakes=(
        Mistake("and_gate", "AND: NAND is the perceptron with weights (-2, -2) and bias 3",
                _gate("AND")),
        Mistake("or_gate", "OR: NAND is the perceptron with weights (-2, -2) and bias 3",
                _gate("OR")),
    ))

XOR = Check(
    "xor", "xor", 2, _gate_inputs, xor_circuit, hidden=False,
    description="XOR from four NAND gates",
    mistakes=(
        Mistake("or_circuit", "OR: XOR needs the middle gate n = NAND(a, b) feeding both "
                "NAND(a, n) and NAND(b, n)", _gate("OR")),
        Mistake("xnor", "XNOR, XOR with an extra inversion at the end", _xnor),
        Mistake("single_nand", "a single NAND gate; XOR is NAND(NAND(a, n), NAND(b, n)) "
                "with n = NAND(a, b)", _gate("NAND")),
        Mistake("and_circuit", "AND, not XOR: XOR is 1 when exactly one input is 1", _gate("AND")),
    ))

HALF_ADDER = Check(
    "half_adder", "half_adder", 2, _gate_inputs, half_adder, hidden=False,
    description="(sum, carry) of two bits from NAND gates",
    mistakes=(
        Mistake("swapped", "sum and carry are swapped: sum = a XOR b, carry = a AND b",
                lambda X: half_adder(X)[::-1]),
        Mistake("carry_is_or", "the carry is a OR b; it is a AND b = NAND(n, n)",
                lambda X: (xor_circuit(X), _gate("OR")(X))),
        Mistake("carry_is_nand", "the carry is NAND(a, b); it is its inversion, "
                "NAND(n, n) with n = NAND(a, b)", lambda X: (xor_circuit(X), _gate("NAND")(X))),
    ))

EXERCISE = Exercise(id="01", title="Perceptrons", references=("tinyrl.nn",),
                    checks=(OUTPUT, UPDATE, NO_CHANGE, NAND, XOR, HALF_ADDER), timeout=5.0)
