"""Backprop against central finite differences: every layer, activation, loss, dropout, L1/L2."""

import numpy as np
import pytest

from tinyrl.nn import (
    MLP,
    Dense,
    Dropout,
    Identity,
    ReLU,
    Sequential,
    Sigmoid,
    Softmax,
    Step,
    Tanh,
    gradcheck,
    losses,
)

rng = np.random.default_rng(0)
X = rng.normal(size=(7, 4))
Y = rng.normal(size=(7, 3))


@pytest.mark.parametrize("activation", [Identity, Step, Sigmoid, Tanh, ReLU, Softmax])
def test_each_activation_between_dense_layers(activation):
    net = Sequential([Dense(4, 5, seed=1), activation(), Dense(5, 3, seed=2)])
    errors = gradcheck(net, X, Y, "quadratic")
    assert set(errors) == {"dense0.W", "dense0.b", "dense1.W", "dense1.b", "input"}
    assert max(errors.values()) < 1e-6, errors


@pytest.mark.parametrize(
    "loss", ["quadratic", "cross_entropy", "binary_cross_entropy", losses.Huber(delta=0.5)]
)
def test_each_loss(loss):
    net = MLP([4, 6, 3], activation="tanh", seed=3)
    targets = {"cross_entropy": rng.integers(0, 3, 7), "binary_cross_entropy": rng.random((7, 3))}
    y = targets.get(loss, 2.0 * Y)  # Huber: residuals on both sides of delta
    assert max(gradcheck(net, X, y, loss).values()) < 1e-6


def test_sigmoid_output_with_quadratic_the_lectures_network():
    net = MLP([4, 5, 3], activation="sigmoid", output_activation="sigmoid", seed=4)
    assert max(gradcheck(net, X, rng.random((7, 3))).values()) < 1e-6


def test_dropout_with_a_fixed_mask():
    net = MLP([4, 8, 3], activation="relu", dropout=0.5, seed=5)
    drop = next(layer for layer in net.layers if isinstance(layer, Dropout))
    with pytest.raises(ValueError, match="fix_mask"):
        gradcheck(net, X, Y)
    mask = rng.random((7, 8)) >= 0.5
    drop.fix_mask(mask)
    assert max(gradcheck(net, X, Y).values()) < 1e-6
    # The mask is really applied: dropped units give exactly zero activations.
    net.forward(X)
    assert np.all(drop._mask[~mask] == 0) and np.allclose(drop._mask[mask], 2.0)


@pytest.mark.parametrize("penalty", [{"l1": 0.05}, {"l2": 0.1}, {"l1": 0.02, "l2": 0.03}])
def test_l1_and_l2_penalties(penalty):
    net = MLP([4, 5, 3], activation="tanh", seed=6, **penalty)
    assert net.penalty() > 0
    assert max(gradcheck(net, X, Y).values()) < 1e-6


def test_gradcheck_catches_a_wrong_backward():
    class BadTanh(Tanh):
        def backward(self, grad_out):
            return grad_out * (1.0 - self._t)  # forgot the square

    net = Sequential([Dense(4, 5, seed=1), BadTanh(), Dense(5, 3, seed=2)])
    errors = gradcheck(net, X, Y)
    assert errors["dense0.W"] > 1e-2 and errors["input"] > 1e-2
    assert errors["dense1.W"] < 1e-6  # layers after the bug are still right


def test_gradcheck_needs_float64():
    net = MLP([4, 3], dtype=np.float32, seed=0)
    with pytest.raises(TypeError, match="float64"):
        gradcheck(net, X, Y)
