"""fit: the lecture's digit classifier, overfitting and its cures, and the errors of fit."""

import numpy as np
import pytest

from tinyrl.nn import (
    MLP,
    Dense,
    Dropout,
    Identity,
    Sequential,
    Sigmoid,
    load_digits,
    optim,
    train_val_test_split,
)


@pytest.fixture(scope="module")
def digits():
    X, y = load_digits()
    return X, y


def test_sigmoid_mlp_reaches_95_percent_on_the_digits():
    """Must show: the lecture's 15 hidden units (64-15-10 here, 784-15-10 in the lecture),
    sigmoid, plain SGD, 1400/397 split, >= 95% in 30 epochs: what `tinyrl digits` runs."""
    from tinyrl.nn.demo import train_digits

    result = train_digits(seed=0, verbose=0)
    assert [layer.W.shape for layer in result.net.layers if hasattr(layer, "W")] == [
        (64, 15),
        (15, 10),
    ]
    assert (result.n_train, result.n_test) == (1400, 397)
    assert result.test_accuracy >= 0.95, f"test accuracy {result.test_accuracy:.3f}"
    loss = result.history.train_loss
    assert result.history.epochs == 30 and loss[-1] < loss[0] / 5


def test_default_linear_output_with_cross_entropy_also_learns(digits):
    parts = train_val_test_split(*digits, test=397, seed=0)
    net = MLP([64, 30, 10], activation="sigmoid", seed=0)
    history = net.fit(
        *parts.train,
        epochs=10,
        batch_size=10,
        optimizer=optim.SGD(lr=0.5),
        validation_data=parts.test,
        verbose=0,
        seed=0,
    )
    assert history.val_accuracy[-1] >= 0.93 and len(history.train_accuracy) == 10


def _overfit(digits, kind):
    """A wide sigmoid net on 150 images; plain, with dropout, or with L2 (seeded)."""
    parts = train_val_test_split(*digits, val=300, test=0, seed=0)
    X_train, y_train = parts.train[0][:150], parts.train[1][:150]
    rng = np.random.default_rng(0)
    l2 = 1e-3 if kind == "l2" else 0.0
    layers = [Dense(64, 300, rng=rng, l2=l2), Sigmoid(), Dense(300, 10, rng=rng, l2=l2), Identity()]
    if kind == "dropout":  # Srivastava et al.'s recipe: 0.2 on the inputs, 0.5 hidden
        layers = [Dropout(0.2, rng=rng)] + layers[:2] + [Dropout(0.5, rng=rng)] + layers[2:]
    history = Sequential(layers).fit(
        X_train,
        y_train,
        epochs=80,
        batch_size=10,
        optimizer=optim.SGD(lr=0.5),
        loss="cross_entropy",
        validation_data=parts.val,
        verbose=0,
        seed=0,
    )
    return np.array(history.train_loss), np.array(history.val_loss)


def test_overfitting_is_visible_and_dropout_and_l2_shrink_the_gap(digits):
    train, val = _overfit(digits, "plain")
    best = int(np.argmin(val))
    assert best < 60  # validation loss bottoms out early ...
    assert val[-1] > val[best] + 0.02  # ... then rises
    assert train[-1] < 0.5 * train[best]  # while the training loss keeps falling
    gap = val[-1] - train[-1]
    for kind in ("dropout", "l2"):
        train_r, val_r = _overfit(digits, kind)
        assert val_r[-1] - train_r[-1] < gap - 0.03, (kind, val_r[-1] - train_r[-1], gap)


def test_fit_never_shuffles_the_callers_arrays():
    rng = np.random.default_rng(0)
    X, y = rng.normal(size=(30, 4)), rng.integers(0, 3, 30)
    X0, y0 = X.copy(), y.copy()
    MLP([4, 5, 3], seed=0).fit(X, y, epochs=2, batch_size=7, verbose=0, seed=0)
    assert np.array_equal(X, X0) and np.array_equal(y, y0)


def test_nan_loss_names_the_epoch_and_the_learning_rate():
    rng = np.random.default_rng(0)
    X, y = rng.normal(size=(50, 3)) * 100, rng.normal(size=(50, 1)) * 100
    net = MLP([3, 64, 1], activation="relu", seed=0)
    with pytest.raises(
        FloatingPointError,
        match=r"at epoch 1 of 5; the learning rate may be "
        r"too high \(optimizer=SGD\(lr=10.0",
    ):
        net.fit(X, y, epochs=5, optimizer=optim.SGD(lr=10.0), loss="quadratic", verbose=0)


@pytest.mark.parametrize(
    "net_kwargs, fit_kwargs, y, match",
    [
        (
            {},
            {},
            np.array([0, 1, 10, 2]),
            r"^labels: expected labels in \[0, 10\) \(one per output unit\), "
            r"got values from 0 to 10$",
        ),
        (
            {},
            {"loss": "huber"},
            np.array([0, 1, 2, 3]),
            r"^y: expected targets of shape \(n, 10\) for loss 'huber', "
            r"got integer labels of shape "
            r"\(4,\)$",
        ),
        (
            {},
            {},
            np.zeros((4, 9)),
            r"^y: expected integer labels of shape \(n,\) or targets of "
            r"shape \(n, 10\), got shape \(4, 9\) and dtype float64$",
        ),
        (
            {"output_activation": "softmax"},
            {},
            np.array([0, 1, 2, 3]),
            r"^loss: expected 'quadratic' or 'huber' for a network that ends in Softmax "
            r"\('cross_entropy' takes logits: "
            r"build the network with output_activation='identity'\), "
            r"got 'cross_entropy'$",
        ),
        (
            {},
            {"optimizer": "sgd"},
            np.array([0, 1, 2, 3]),
            r"^optimizer: expected an optim.Optimizer, e.g. optim.SGD\(lr=3.0\), got str 'sgd'$",
        ),
        ({}, {"epochs": 0}, np.array([0, 1, 2, 3]), r"^epochs: expected an int >= 1, got 0$"),
        (
            {},
            {"batch_size": True},
            np.array([0, 1, 2, 3]),
            r"^batch_size: expected an int >= 1, got bool True$",
        ),
        ({}, {}, np.array([0, 1, 2]), r"^y: expected 4 rows like X, got 3$"),
    ],
)
def test_fit_errors(net_kwargs, fit_kwargs, y, match):
    net = MLP([64, 5, 10], seed=0, **net_kwargs)
    with pytest.raises((ValueError, TypeError), match=match):
        net.fit(np.zeros((4, 64)), y, verbose=0, **fit_kwargs)
    with pytest.raises(
        ValueError,
        match=r"^X: expected an array of shape \(any, 64\), got "
        r"shape \(4, 8, 8\)$",
    ):
        MLP([64, 10]).fit(np.zeros((4, 8, 8)), np.zeros(4, int), verbose=0)
    with pytest.raises(
        ValueError,
        match=r"^validation_data\[1\]: expected 3 rows like "
        r"validation_data\[0\], got 2$",
    ):
        MLP([64, 10]).fit(
            np.zeros((4, 64)),
            np.zeros(4, int),
            verbose=0,
            validation_data=(np.zeros((3, 64)), np.zeros(2, int)),
        )


@pytest.mark.parametrize(
    "where, match",
    [
        ("X", r"^X: expected finite values, got nan at index \(2, 1\)$"),
        ("y", r"^y: expected finite values, got inf at index \(3, 0\)$"),
        ("X_val", r"^validation_data\[0\]: expected finite values, got -inf at index \(0, 2\)$"),
        ("y_val", r"^validation_data\[1\]: expected finite values, got nan at index \(1, 0\)$"),
    ],
)
def test_non_finite_data_is_refused_before_training_naming_the_argument(where, match):
    """A NaN input used to surface as a NaN loss that blamed the learning rate."""
    rng = np.random.default_rng(0)
    data = {
        "X": rng.normal(size=(8, 3)),
        "y": rng.normal(size=(8, 1)),
        "X_val": rng.normal(size=(4, 3)),
        "y_val": rng.normal(size=(4, 1)),
    }
    index, value = {
        "X": ((2, 1), np.nan),
        "y": ((3, 0), np.inf),
        "X_val": ((0, 2), -np.inf),
        "y_val": ((1, 0), np.nan),
    }[where]
    data[where][index] = value
    net = MLP([3, 4, 1], seed=0)
    before = {k: v.copy() for k, v in net.parameters().items()}
    sgd = optim.SGD(lr=0.1)
    with pytest.raises(ValueError, match=match):
        net.fit(
            data["X"],
            data["y"],
            loss="quadratic",
            optimizer=sgd,
            verbose=0,
            validation_data=(data["X_val"], data["y_val"]),
        )
    assert sgd.t == 0 and all(np.array_equal(v, before[k]) for k, v in net.parameters().items())
