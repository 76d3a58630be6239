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
    """X of shape (8, 3) with rows that tell every known mistake from the rule and from
    each other: z = w.x + b is b (a zero row), 0 (``>=``), 1 + b with w.x = 1 (the bias
    read as a threshold, ``w.x > b``), and -1 (``np.sign``); the other rows are bits."""
    w = rng.choice([-3.0, -2.0, -1.0, 1.0, 2.0, 3.0], size=3)
    w[0] = rng.choice([-1.0, 1.0])  # so that x = c w0 e_0 gives w.x = c exactly
    b = float(rng.choice([-3.0, -2.0, 2.0, 3.0]))
    X = rng.integers(0, 2, size=(8, 3)).astype(float)
    X[0] = 0.0  # z = b: catches a missing bias
    X[1] = [-b * w[0], 0.0, 0.0]  # z = 0: catches ">="
    X[2] = [w[0], 0.0, 0.0]  # w.x = 1 lies between 0 and b or z = 1 + b: "w.x > b"
    X[3] = [(-1.0 - b) * w[0], 0.0, 0.0]  # z = -1: np.sign gives -1
    return X[rng.permutation(8)], w, b


def _step(z):
    return (z > 0).astype(int)


OUTPUT = Check(
    "perceptron_output",
    "perceptron_output",
    2,
    _output_inputs,
    lambda X, w, b: Perceptron(w, b).predict(X),
    description="step(X w + b), shape (batch,)",
    mistakes=(
        Mistake(
            "fires_at_zero",
            "the step fires at w.x + b = 0; the perceptron outputs 1 only when w.x + b > 0",
            lambda X, w, b: (X @ w + b >= 0).astype(int),
        ),
        Mistake(
            "no_bias", "the bias b was left out of the weighted sum", lambda X, w, b: _step(X @ w)
        ),
        Mistake(
            "bias_as_threshold",
            "the bias was used as a threshold (w.x > b); the "
            "bias is added to the sum: output 1 when w.x + b > 0, that is w.x > -b",
            lambda X, w, b: _step(X @ w - b),
        ),
        Mistake(
            "no_step", "the weighted sum w.x + b without the step to 0/1", lambda X, w, b: X @ w + b
        ),
        Mistake(
            "plus_minus_one",
            "the output is -1/+1; the perceptron outputs 0 or 1",
            lambda X, w, b: np.where(X @ w + b > 0, 1, -1),
        ),
        Mistake(
            "sign",
            "np.sign was used as the step: it gives -1 below the threshold; "
            "the perceptron outputs 0 there (and 1 only when w.x + b > 0)",
            lambda X, w, b: np.sign(X @ w + b).astype(int),
        ),
    ),
)


# -- perceptron_update ---------------------------------------------------------------------
def _misclassified(rng, lr, above):
    """A sample (w, b, x, y) with z = w.x + b above 0 (``above``) or below, that the
    perceptron gets wrong; its output changes without the bias (so a rule whose output
    leaves b out fails), z is not 0 or 1 (so y - z differs from y - output), and
    lr (y - z) != y - output (so that it differs from leaving lr out)."""
    while True:
        w = rng.integers(-3, 4, size=3).astype(float)
        b = float(rng.integers(-3, 4))
        x = rng.integers(0, 2, size=3).astype(float)
        x[0] = 1.0  # a non-zero input moves the weights
        z = float(x @ w + b)
        y = 1 - int(z > 0)
        if (
            (z > 0) == above
            and (x @ w > 0) != (z > 0)
            and z not in (0.0, 1.0)
            and (lr * (y - z) != y - (1 - y))
        ):
            return w, b, x, y


def _update_inputs(rng):
    """Two misclassified samples, one with w.x + b > 0 (y = 0), one below 0 (y = 1)."""
    lr = float(rng.choice([0.1, 0.25, 0.5]))
    rows = [_misclassified(rng, lr, above) for above in (True, False)]
    W, B, X, Y = (np.array(column) for column in zip(*rows))
    return W, B.astype(float), X, Y.astype(int), lr


def _rule(w, b, x, y, lr):
    """tinyrl's rule: one epoch of Perceptron.fit on the one sample is one update."""
    p = Perceptron(w, b)
    p.fit(x[None, :], [y], epochs=1, lr=lr)
    return p.weights, p.bias


def _output_rule(output):
    """The rule with ``output(w, b, x)`` in place of the perceptron's own output."""

    def rule(w, b, x, y, lr):
        error = y - output(w, b, x)
        return w + lr * error * x, b + lr * error

    return rule


def _error(w, b, x, y):
    return y - int(x @ w + b > 0)


def each_sample(f, W, B, X, Y, lr):
    """Driver: one update per row, from weights W[i], bias B[i], on sample X[i], Y[i]."""
    return [f(W[i], float(B[i]), X[i], int(Y[i]), lr) for i in range(len(X))]


_TWO_SAMPLES = (
    "perceptron_update(W[0], B[0], X[0], Y[0], lr)\nperceptron_update(W[1], B[1], X[1], Y[1], lr)"
)


UPDATE_WITHOUT_BIAS = Mistake(
    "update_output_without_bias",
    "the rule's output leaves out the bias: the error is "
    "y - output with output = step(w.x + b), not step(w.x)",
    _output_rule(lambda w, b, x: int(x @ w > 0)),
)

UPDATE = Check(
    "perceptron_update",
    "perceptron_update",
    2,
    _update_inputs,
    _rule,
    cases=4,
    call=each_sample,
    template=_TWO_SAMPLES,
    description="one step of the rule on a misclassified sample (w.x + b above and below 0)",
    mistakes=(
        Mistake(
            "wrong_sign",
            "the update has the wrong sign: w <- w + lr (y - output) x",
            lambda w, b, x, y, lr: (w - lr * _error(w, b, x, y) * x, b - lr * _error(w, b, x, y)),
        ),
        Mistake(
            "bias_not_updated",
            "the bias was not updated: b <- b + lr (y - output)",
            lambda w, b, x, y, lr: (w + lr * _error(w, b, x, y) * x, b),
        ),
        Mistake(
            "no_learning_rate",
            "the learning rate lr was left out",
            lambda w, b, x, y, lr: (w + _error(w, b, x, y) * x, b + _error(w, b, x, y)),
        ),
        Mistake(
            "error_from_sum",
            "the error uses w.x + b instead of the perceptron's 0/1 "
            "output (that is the delta rule, not the perceptron rule)",
            lambda w, b, x, y, lr: (w + lr * (y - (x @ w + b)) * x, b + lr * (y - (x @ w + b))),
        ),
        UPDATE_WITHOUT_BIAS,
    ),
)


def _no_change_inputs(rng):
    """Two samples that (w, b) already classifies right: one exactly on the threshold
    (z = 0, output 0, y = 0), one with z > 0 although w.x <= 0 (y = 1)."""
    w = rng.choice([-3.0, -2.0, -1.0, 1.0, 2.0, 3.0], size=3)
    w[0] = rng.choice([-1.0, 1.0])
    b = float(rng.choice([1.0, 2.0, 3.0]))
    X = np.zeros((2, 3))
    X[0, 0] = -b * w[0]  # z = 0
    X[1, 0] = (1.0 - b) * w[0]  # w.x = 1 - b <= 0, z = 1
    lr = float(rng.choice([0.1, 0.25, 0.5]))
    return np.array([w, w]), np.array([b, b]), X, np.array([0, 1]), lr


NO_CHANGE = Check(
    "perceptron_update_correct",
    "perceptron_update",
    1,
    _no_change_inputs,
    _rule,
    call=each_sample,
    description="no change when the sample is already classified right (also at w.x + b = 0)",
    template="perceptron_update(W[0], B[0], X[0], Y[0], lr)  # w.x + b = 0: output 0 = y\n"
    "perceptron_update(W[1], B[1], X[1], Y[1], lr)  # w.x + b > 0: output 1 = y",
    mistakes=(
        Mistake(
            "always_updates",
            "the weights change although the output was already "
            "right: the rule moves them by lr (y - output) x, which is 0 then",
            lambda w, b, x, y, lr: (w + lr * (2 * y - 1) * x, b + lr * (2 * y - 1)),
        ),
        Mistake(
            "update_fires_at_zero",
            "the rule's output fires at w.x + b = 0 (>=): the "
            "perceptron outputs 1 only when w.x + b > 0, so a sample exactly on the "
            "threshold with y = 0 is already right",
            _output_rule(lambda w, b, x: int(x @ w + b >= 0)),
        ),
        UPDATE_WITHOUT_BIAS,
    ),
)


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


def _column(gate):
    return lambda X: gate(X)[:, None]


def _typo_circuits():
    """XOR's four NAND gates with one input typed wrong (one of a, b, n for another),
    those whose truth table is no other known mistake: the forms of ``inner_gate_typo``."""

    def nand_(p, q):
        return 1 - p * q

    def circuit(slots):
        def xor_typo(X):
            v = {"a": np.asarray(X, dtype=int)[:, 0], "b": np.asarray(X, dtype=int)[:, 1]}
            v["n"] = nand_(v[slots[0]], v[slots[1]])
            return nand_(nand_(v[slots[2]], v[slots[3]]), nand_(v[slots[4]], v[slots[5]]))

        return xor_typo

    right = ("a", "b", "a", "n", "b", "n")
    known = {tuple(truth_table(g)[1]) for g in ("XOR", "OR", "NAND", "AND")}
    known.add(tuple(1 - truth_table("XOR")[1]))
    rows, forms = truth_table("XOR")[0], {}
    for i in range(6):
        for other in "abn":
            slots = right[:i] + (other,) + right[i + 1 :]
            if other == right[i] or (i < 2 and other == "n"):
                continue
            table = tuple(circuit(slots)(rows))
            if table not in known and table not in forms:
                forms[table] = circuit(slots)
    return tuple(forms.values())


_TYPOS = _typo_circuits()

NAND = Check(
    "nand",
    "nand",
    1,
    _gate_inputs,
    lambda X: nand_perceptron().predict(X),
    hidden=False,
    description="the NAND perceptron: w = (-2, -2), b = 3",
    mistakes=(
        Mistake(
            "and_gate", "AND: NAND is the perceptron with weights (-2, -2) and bias 3", _gate("AND")
        ),
        Mistake(
            "or_gate", "OR: NAND is the perceptron with weights (-2, -2) and bias 3", _gate("OR")
        ),
        Mistake(
            "nand_no_bias",
            "the bias 3 is missing: with the weights (-2, -2) alone "
            "w.x is never above 0, so every output is 0",
            lambda X: np.zeros(len(X), dtype=int),
        ),
        Mistake(
            "column_output",
            "one output per row, but as a column of shape (batch, 1): "
            "return shape (batch,) (the weights as a vector of shape (2,), not (2, 1))",
            _column(lambda X: nand_perceptron().predict(X)),
        ),
    ),
)

XOR = Check(
    "xor",
    "xor",
    2,
    _gate_inputs,
    xor_circuit,
    hidden=False,
    description="XOR from four NAND gates",
    mistakes=(
        Mistake(
            "or_circuit",
            "OR: XOR needs the middle gate n = NAND(a, b) feeding both NAND(a, n) and NAND(b, n)",
            _gate("OR"),
        ),
        Mistake("xnor", "XNOR, XOR with an extra inversion at the end", _xnor),
        Mistake(
            "single_nand",
            "a single NAND gate; XOR is NAND(NAND(a, n), NAND(b, n)) with n = NAND(a, b)",
            _gate("NAND"),
        ),
        Mistake("and_circuit", "AND, not XOR: XOR is 1 when exactly one input is 1", _gate("AND")),
        Mistake(
            "inner_gate_typo",
            "one gate gets a wrong input (a typo?): XOR(a, b) = "
            "NAND(NAND(a, n), NAND(b, n)) with n = NAND(a, b); check the two inputs of "
            "each of the four gates",
            _TYPOS[0],
            also=_TYPOS[1:],
        ),
    ),
)

HALF_ADDER = Check(
    "half_adder",
    "half_adder",
    2,
    _gate_inputs,
    half_adder,
    hidden=False,
    description="(sum, carry) of two bits from NAND gates",
    mistakes=(
        Mistake(
            "swapped",
            "sum and carry are swapped: sum = a XOR b, carry = a AND b",
            lambda X: half_adder(X)[::-1],
        ),
        Mistake(
            "carry_is_or",
            "the carry is a OR b; it is a AND b = NAND(n, n)",
            lambda X: (xor_circuit(X), _gate("OR")(X)),
        ),
        Mistake(
            "carry_is_nand",
            "the carry is NAND(a, b); it is its inversion, NAND(n, n) with n = NAND(a, b)",
            lambda X: (xor_circuit(X), _gate("NAND")(X)),
        ),
        Mistake(
            "sum_is_plus",
            "the sum bit is a + b (2 for 1 + 1); a half adder's sum bit "
            "is a XOR b, and the carry holds the 2",
            lambda X: (np.asarray(X)[:, 0] + np.asarray(X)[:, 1], half_adder(X)[1]),
        ),
    ),
)

EXERCISE = Exercise(
    id="01",
    title="Perceptrons",
    references=("tinyrl.nn",),
    checks=(OUTPUT, UPDATE, NO_CHANGE, NAND, XOR, HALF_ADDER),
    timeout=5.0,
)
