"""Dense, activations and Dropout: initialisers, numerics, modes, errors, batch vs loop."""

import warnings

import numpy as np
import pytest

from tinyrl.nn import (
    MLP,
    Dense,
    Dropout,
    ReLU,
    Sequential,
    Sigmoid,
    Softmax,
    Step,
    Tanh,
)


@pytest.mark.parametrize(
    "init, variance",
    [("normal", 1 / 200), ("he", 2 / 200), ("glorot", 2 / (200 + 300)), ("pytorch", 1 / (3 * 200))],
)  # U(+-1/sqrt(n_in))
def test_initialisers_have_their_variance(init, variance):
    W = Dense(200, 300, init=init, seed=0).W
    assert W.shape == (200, 300)
    assert abs(W.mean()) < 3 * np.sqrt(variance / W.size)
    assert W.var() == pytest.approx(variance, rel=0.02)
    assert np.array_equal(W, Dense(200, 300, init=init, seed=0).W)
    assert not np.array_equal(W, Dense(200, 300, init=init, seed=1).W)


def test_pytorch_init_draws_biases_too_within_nn_linears_bound():
    """PyTorch's ``nn.Linear``: W and b uniform on +-1/sqrt(in_features); other inits: b = 0."""
    layer = Dense(200, 300, init="pytorch", seed=0)
    bound = 1 / np.sqrt(200)
    assert np.abs(layer.W).max() <= bound and np.abs(layer.W).max() > 0.99 * bound
    assert np.abs(layer.b).max() <= bound
    assert layer.b.std() == pytest.approx(bound / np.sqrt(3), rel=0.15)  # U(-a, a): a/sqrt(3)
    assert not Dense(200, 300, init="glorot", seed=0).b.any()


def test_sigmoid_and_softmax_never_overflow():
    Z = np.array([[-1e4, -800.0, 0.0, 800.0, 1e4]])
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # any overflow warning fails the test
        s = Sigmoid().forward(Z)
        p = Softmax().forward(Z)
    assert s.tolist() == [[0.0, 0.0, 0.5, 1.0, 1.0]]
    assert np.isclose(Sigmoid().forward(np.array([[2.0]]))[0, 0], 1 / (1 + np.exp(-2.0)))
    assert np.all(np.isfinite(p)) and p.sum() == pytest.approx(1.0) and p[0, -1] == 1.0


def test_step_is_the_perceptron_threshold_and_passes_no_gradient():
    step = Step()
    assert step.forward(np.array([[-1.0, 0.0, 2.0]])).tolist() == [[0.0, 0.0, 1.0]]
    assert not step.backward(np.ones((1, 3))).any()


def test_dropout_inverted_scaling_and_modes():
    drop = Dropout(0.5, seed=0)
    X = np.ones((2000, 50))
    out = drop.forward(X)
    kept = out != 0
    assert 0.47 < kept.mean() < 0.53
    assert np.all(out[kept] == 2.0)  # survivors scaled by 1 / (1 - p)
    assert out.mean() == pytest.approx(1.0, abs=0.02)  # so eval needs no rescaling
    grad = drop.backward(np.ones_like(X))
    assert np.array_equal(grad != 0, kept)  # same mask in the backward pass
    drop.training = False
    assert drop.forward(X) is X and drop.backward(X) is X


def test_network_eval_mode_switches_dropout_off():
    net = MLP([5, 40, 2], dropout=0.5, seed=0)
    X = np.ones((3, 5))
    assert not np.array_equal(net.forward(X), net.forward(X))  # training: new masks
    net.eval()
    assert np.array_equal(net.forward(X), net.forward(X))
    assert net.train().layers[2].training
    assert np.array_equal(net.predict(X), net.predict(X)) and net.training


def test_batched_backprop_equals_the_sum_of_per_sample_gradients():
    rng = np.random.default_rng(0)
    net = MLP([6, 7, 5, 3], activation="tanh", seed=0)
    X, G = rng.normal(size=(9, 6)), rng.normal(size=(9, 3))
    net.forward(X)
    grad_in = net.backward(G)
    batched = {k: v.copy() for k, v in net.gradients().items()}
    summed = {k: np.zeros_like(v) for k, v in batched.items()}
    rows = []
    for i in range(len(X)):  # the textbook loop, one sample at a time
        net.forward(X[i : i + 1])
        rows.append(net.backward(G[i : i + 1]))
        for k, v in net.gradients().items():
            summed[k] += v
    for k in batched:
        np.testing.assert_allclose(batched[k], summed[k], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(grad_in, np.vstack(rows), rtol=1e-12)


def test_backward_sets_gradients_rather_than_accumulating():
    net = MLP([3, 4, 2], seed=0)
    X, G = np.ones((2, 3)), np.ones((2, 2))
    net.forward(X)
    net.backward(G)
    first = {k: v.copy() for k, v in net.gradients().items()}
    net.backward(G)
    for k, v in net.gradients().items():
        np.testing.assert_array_equal(v, first[k])


def test_float32_stays_float32():
    net = MLP([4, 8, 2], activation="relu", seed=0, dtype=np.float32)
    out = net.forward(np.ones((3, 4)))  # float64 input is cast
    grad_in = net.backward(np.ones((3, 2)))
    assert out.dtype == grad_in.dtype == np.float32
    assert all(v.dtype == np.float32 for v in {**net.parameters(), **net.gradients()}.values())


def test_wrong_input_width_names_the_layer_and_the_widths():
    net = MLP([64, 30, 10], seed=0)
    with pytest.raises(
        ValueError,
        match=r"^dense0 input: expected an array of shape "
        r"\(batch, 64\), got shape \(5, 63\)$",
    ):
        net.forward(np.zeros((5, 63)))
    with pytest.raises(
        ValueError,
        match=r"^dense0 input: expected an array of shape "
        r"\(batch, 64\), got shape \(64,\) \(a single sample "
        r"x needs x\[None, :\]\)$",
    ):
        net.forward(np.zeros(64))
    with pytest.raises(
        ValueError,
        match=r"^layers: expected dense1 to take the 20 outputs of "
        r"dense0, got n_in=30$",
    ):
        Sequential([Dense(64, 20), Sigmoid(), Dense(30, 10)])


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (
            {"init": "xavier"},
            r"^init: expected one of 'normal', 'glorot', 'he', 'pytorch', got str "
            r"'xavier'$",
        ),
        ({"l2": -1.0}, r"^l2: expected a number >= 0, got -1.0$"),
        ({"l1": "0.1"}, r"^l1: expected a number >= 0, got str '0.1'$"),
        ({"dtype": np.int32}, r"^dtype: expected float32 or float64, got int32$"),
        ({"n_out": 0}, r"^n_out: expected an int >= 1, got 0$"),
        ({"n_in": 3.0}, r"^n_in: expected an int >= 1, got float 3.0$"),
    ],
)
def test_dense_validates_its_arguments(kwargs, match):
    with pytest.raises((ValueError, TypeError), match=match):
        Dense(**{"n_in": 3, "n_out": 2, **kwargs})


def test_other_constructor_errors():
    with pytest.raises(ValueError, match=r"^p: expected a number in \[0, 1\), got 1.0$"):
        Dropout(1.0)
    with pytest.raises(
        ValueError,
        match=r"^activation: expected one of 'identity', 'linear', "
        r"'relu', 'sigmoid', 'softmax', 'step', 'tanh', got str "
        r"'swish'$",
    ):
        MLP([3, 2], activation="swish")
    with pytest.raises(
        ValueError,
        match=r"^output_activation: expected one of .* got NoneType "
        r"None$",
    ):
        MLP([3, 2], output_activation=None)
    with pytest.raises(
        TypeError,
        match=r"^sizes: expected the layer widths once, as MLP\(sizes\) "
        r"or MLP\(layers=sizes\), got both$",
    ):
        MLP([3, 2], layers=[3, 2])
    with pytest.raises(ValueError, match=r"^sizes\[1\]: expected an int >= 1, got 0$"):
        MLP([3, 0, 2])
    with pytest.raises(
        ValueError,
        match=r"^sizes: expected at least two widths \(input \.\.\. "
        r"output\), got list \[3\]$",
    ):
        MLP([3])
    with pytest.raises(
        TypeError,
        match=r"^layers: expected a non-empty list of Layer objects, "
        r"got list \[\]$",
    ):
        Sequential([])
    assert isinstance(MLP(layers=[3, 4, 2], activation="relu").layers[1], ReLU)
    assert isinstance(MLP([3, 4, 2], activation="tanh").layers[1], Tanh)
