"""The perceptron, the perceptron rule and NAND circuits (lecture: perceptron and NAND gate)."""

import numpy as np
import pytest

from tinyrl.nn import (
    GATES,
    Perceptron,
    half_adder,
    nand_perceptron,
    truth_table,
    xor_circuit,
)


def test_nand_perceptron_reproduces_the_truth_table():
    X, y = truth_table("NAND")
    p = nand_perceptron()
    assert p.weights.tolist() == [-2.0, -2.0] and p.bias == 3.0
    # The lecture's sums: 3, 1, 1, -1.
    assert p.weighted_sum(X).tolist() == [3.0, 1.0, 1.0, -1.0]
    assert p.predict(X).tolist() == y.tolist() == [1, 1, 1, 0]


@pytest.mark.parametrize("gate", ["AND", "OR", "NAND"])
def test_perceptron_rule_learns_linearly_separable_gates(gate):
    X, y = truth_table(gate)
    p = Perceptron(np.zeros(2), 0.0)
    history = p.fit(X, y, epochs=50)
    assert history.converged
    assert history.errors[-1] == 0 and history.epochs == len(history.errors)
    assert p.predict(X).tolist() == y.tolist()


def test_perceptron_rule_reports_no_convergence_on_xor():
    X, y = truth_table("XOR")
    history = Perceptron(np.zeros(2)).fit(X, y, epochs=100)
    assert not history.converged
    assert history.epochs == 100 and min(history.errors) > 0


def test_nand_circuit_computes_xor_and_a_half_adder():
    X, y = GATES["XOR"]
    assert xor_circuit(X).tolist() == y.tolist()
    total, carry = half_adder(X)
    assert (2 * carry + total).tolist() == X.sum(axis=1).tolist()


def test_errors_name_the_argument():
    with pytest.raises(
        ValueError,
        match=r"^X: expected an array of shape \(batch, 2\), got "
        r"shape \(4, 3\)$",
    ):
        nand_perceptron().predict(np.zeros((4, 3)))
    with pytest.raises(ValueError, match=r"^y: expected 2 labels 0 or 1, got array\(\[0, 2\]\)$"):
        Perceptron([0.0, 0.0]).fit(np.zeros((2, 2)), [0, 2])
    with pytest.raises(
        ValueError,
        match=r"^gate: expected one of 'AND', 'NAND', 'OR', 'XOR', got "
        r"str 'NOR'$",
    ):
        truth_table("NOR")
    with pytest.raises(
        ValueError,
        match=r"^weights: expected a non-empty 1-D array, got shape "
        r"\(0,\)$",
    ):
        Perceptron([])
    with pytest.raises(ValueError, match=r"^lr: expected a number > 0, got 0.0$"):
        Perceptron([0.0, 0.0]).fit(np.zeros((2, 2)), [0, 1], lr=0)
    with pytest.raises(TypeError, match=r"^epochs: expected an int >= 0, got float 10.0$"):
        Perceptron([0.0, 0.0]).fit(np.zeros((2, 2)), [0, 1], epochs=10.0)
