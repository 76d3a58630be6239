"""Sequential/MLP: names, copies, parameter transfer, save/load, seeding."""

import numpy as np
import pytest

from tinyrl.nn import MLP, Dense, Dropout, Sequential, Sigmoid, losses, optim

X = np.random.default_rng(0).normal(size=(6, 4))


def test_parameters_and_gradients_by_name():
    net = MLP([4, 5, 3], activation="relu", seed=0)
    params, grads = net.parameters(), net.gradients()
    assert list(params) == list(grads) == ["dense0.W", "dense0.b", "dense1.W", "dense1.b"]
    assert params["dense0.W"].shape == grads["dense0.W"].shape == (4, 5)
    assert params["dense1.b"].shape == (3,)
    assert [layer.name for layer in net.layers] == ["dense0", "relu0", "dense1", "identity0"]
    assert net.n_in == 4 and net.n_out == 3


def test_backward_returns_the_input_gradient_and_can_skip_it():
    net = MLP([4, 5, 3], seed=0)
    net.forward(X)
    assert net.backward(np.ones((6, 3))).shape == X.shape
    assert net.backward(np.ones((6, 3)), input_grad=False) is None


def test_copy_shares_no_arrays():
    net = MLP([4, 5, 3], dropout=0.5, seed=0)
    twin = net.copy()
    for (name, a), b in zip(net.parameters().items(), twin.parameters().values(), strict=True):
        assert np.array_equal(a, b) and not np.shares_memory(a, b), name
    for a, b in zip(net.gradients().values(), twin.gradients().values(), strict=True):
        assert not np.shares_memory(a, b)
    twin.parameters()["dense0.W"][...] = 0.0
    assert net.parameters()["dense0.W"].any()


def test_set_parameters_copies_in_place_and_blends_with_tau():
    online, target = MLP([4, 5, 3], seed=0), MLP([4, 5, 3], seed=1)
    W = target.parameters()["dense0.W"]
    old = W.copy()
    target.set_parameters(online.parameters(), tau=0.25)
    np.testing.assert_allclose(W, 0.25 * online.parameters()["dense0.W"] + 0.75 * old)
    target.load_parameters_from(online)
    assert target.parameters()["dense0.W"] is W  # same array, new values
    np.testing.assert_array_equal(target.predict(X), online.predict(X))
    online.parameters()["dense0.W"][0, 0] += 1.0
    assert target.parameters()["dense0.W"][0, 0] != online.parameters()["dense0.W"][0, 0]
    with pytest.raises(
        ValueError,
        match=r"^params\['dense0.W'\]: expected shape \(4, 5\), got "
        r"shape \(4, 6\)$",
    ):
        target.set_parameters(MLP([4, 6, 3]).parameters())
    with pytest.raises(
        ValueError,
        match=r"^params: expected the keys \['dense0.W', 'dense0.b', "
        r"'dense1.W', 'dense1.b'\], got no \['dense0.W', ",
    ):
        target.set_parameters({})
    with pytest.raises(ValueError, match=r"^tau: expected a number in \(0, 1\], got 0.0$"):
        target.set_parameters(online.parameters(), tau=0)


def test_save_then_load_gives_identical_predictions(tmp_path):
    net = MLP(
        [4, 7, 3],
        activation="tanh",
        output_activation="sigmoid",
        dropout=0.3,
        l2=1e-3,
        seed=0,
        dtype=np.float32,
    )
    net.fit(X, np.arange(6) % 3, epochs=2, batch_size=2, loss="quadratic", verbose=0, seed=0)
    path = tmp_path / "net.npz"
    net.save(path)
    with np.load(path, allow_pickle=False) as data:  # no pickled objects inside
        assert "__architecture__" in data and data["dense0.W"].dtype == np.float32
    loaded = MLP.load(path)
    assert type(loaded) is MLP and repr(loaded) == repr(net)
    np.testing.assert_array_equal(loaded.predict(X), net.predict(X))
    assert isinstance(loaded.layers[2], Dropout) and loaded.layers[0].l2 == 1e-3
    plain = Sequential([Dense(4, 2, seed=3), Sigmoid()])
    plain.save(tmp_path / "plain.npz")
    np.testing.assert_array_equal(
        Sequential.load(tmp_path / "plain.npz").forward(X), plain.forward(X)
    )


def test_same_seed_same_weights_and_history_bit_for_bit():
    rng = np.random.default_rng(1)
    Xs, ys = rng.normal(size=(40, 4)), rng.integers(0, 3, 40)

    def run(seed):
        net = MLP([4, 8, 3], dropout=0.2, seed=seed)
        history = net.fit(
            Xs, ys, epochs=3, batch_size=8, optimizer=optim.Adam(lr=0.01), verbose=0, seed=seed
        )
        return net, history

    (a, ha), (b, hb), (_, hc) = run(0), run(0), run(1)
    for name in a.parameters():
        assert np.array_equal(a.parameters()[name], b.parameters()[name])
    assert ha == hb and ha != hc


def test_train_step_reduces_the_loss():
    net = MLP([4, 8, 1], activation="tanh", seed=0)
    y = X.sum(axis=1, keepdims=True)
    sgd = optim.SGD(lr=0.05)
    first = net.train_step(X, y, loss=losses.quadratic, optimizer=sgd)
    for _ in range(50):
        last = net.train_step(X, y, loss=losses.quadratic, optimizer=sgd, clip_norm=10.0)
    assert last < 0.5 * first
