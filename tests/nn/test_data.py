"""Data sets and utilities: digits, IDX/MNIST files, one-hot, splits, minibatches, scaling."""

import gzip

import numpy as np
import pytest

from tinyrl.nn import (
    Standardiser,
    load_digits,
    load_mnist,
    minibatches,
    one_hot,
    read_idx,
    train_val_test_split,
)


def test_load_digits_from_package_data():
    X, y = load_digits()
    assert X.shape == (1797, 64) and y.shape == (1797,)
    assert X.min() == 0.0 and X.max() == 1.0
    assert np.bincount(y).tolist()[:2] == [178, 182] and set(y) == set(range(10))


def _write_idx(path, array, type_code, compress):
    header = bytes([0, 0, type_code, array.ndim]) + np.array(array.shape, ">u4").tobytes()
    content = header + array.astype(array.dtype.newbyteorder(">")).tobytes()
    opener = gzip.open if compress else open
    with opener(path, "wb") as f:
        f.write(content)


@pytest.mark.parametrize("compress", [False, True])
def test_read_idx_and_load_mnist(tmp_path, compress):
    rng = np.random.default_rng(0)
    images = rng.integers(0, 256, size=(5, 28, 28)).astype(np.uint8)
    labels = np.array([3, 1, 4, 1, 5], dtype=np.uint8)
    ext = ".gz" if compress else ""
    _write_idx(tmp_path / f"t10k-images-idx3-ubyte{ext}", images, 0x08, compress)
    _write_idx(tmp_path / f"t10k-labels-idx1-ubyte{ext}", labels, 0x08, compress)
    assert np.array_equal(read_idx(tmp_path / f"t10k-images-idx3-ubyte{ext}"), images)
    X, y = load_mnist(tmp_path, kind="test")
    assert X.shape == (5, 784) and y.tolist() == [3, 1, 4, 1, 5]
    np.testing.assert_allclose(X[2], images[2].ravel() / 255.0)
    floats = rng.normal(size=(2, 3)).astype(np.float32)
    _write_idx(tmp_path / "floats.idx", floats, 0x0D, compress)
    assert np.array_equal(read_idx(tmp_path / "floats.idx"), floats)
    with pytest.raises(FileNotFoundError, match="train-images-idx3-ubyte"):
        load_mnist(tmp_path, kind="train")
    with pytest.raises(
        ValueError,
        match=r"^kind: expected one of 'train', 'test', got str "
        r"'validation'$",
    ):
        load_mnist(tmp_path, kind="validation")


def test_read_idx_rejects_other_and_truncated_files(tmp_path):
    (tmp_path / "bad").write_bytes(b"PK\x03\x04rest")
    with pytest.raises(
        ValueError,
        match=r"bad: expected an IDX file \(magic bytes 00 00 "
        r"<type> <ndim>\), got b'PK\\x03\\x04'$",
    ):
        read_idx(tmp_path / "bad")
    _write_idx(tmp_path / "short", np.zeros((4, 2), np.uint8), 0x08, False)
    (tmp_path / "short").write_bytes((tmp_path / "short").read_bytes()[:-3])
    with pytest.raises(
        ValueError,
        match=r"short: expected 20 bytes for the shape \(4, 2\) "
        r"its header announces, got 17 bytes$",
    ):
        read_idx(tmp_path / "short")


def test_one_hot():
    np.testing.assert_array_equal(one_hot([1, 0, 2]), np.eye(3)[[1, 0, 2]])
    with pytest.raises(
        ValueError,
        match=r"^labels: expected labels in \[0, 3\) \(one per "
        r"output unit\), got values from 0 to 3$",
    ):
        one_hot([0, 3], 3)
    with pytest.raises(
        ValueError,
        match=r"^labels: expected a 1-D array of integer class "
        r"labels, got shape \(2,\) and dtype float64$",
    ):
        one_hot([0.5, 1.0])


def test_split_is_seeded_disjoint_and_complete():
    X = np.arange(100).reshape(50, 2)
    y = np.arange(50)
    parts = train_val_test_split(X, y, val=0.2, test=5, seed=0)
    sizes = [len(part[1]) for part in (parts.train, parts.val, parts.test)]
    assert sizes == [35, 10, 5]
    ids = np.concatenate([parts.train[1], parts.val[1], parts.test[1]])
    assert sorted(ids.tolist()) == list(range(50))
    assert np.array_equal(parts.train[0][:, 0] // 2, parts.train[1])  # rows stay paired
    again = train_val_test_split(X, y, val=0.2, test=5, seed=0)
    assert np.array_equal(again.test[1], parts.test[1])
    with pytest.raises(
        ValueError,
        match=r"^val \+ test: expected at most the 50 samples, "
        r"got 30 \+ 30 = 60$",
    ):
        train_val_test_split(X, y, val=30, test=30)
    with pytest.raises(ValueError, match=r"^test: expected an int in \[0, 50\], got 51$"):
        train_val_test_split(X, y, test=51)
    with pytest.raises(ValueError, match=r"^val: expected a number in \[0, 1\), got 1.5$"):
        train_val_test_split(X, y, val=1.5)
    with pytest.raises(TypeError, match=r"^test: expected an int in \[0, 50\], got str '0.2'$"):
        train_val_test_split(X, y, test="0.2")
    with pytest.raises(ValueError, match=r"^y: expected 50 rows like X, got 49$"):
        train_val_test_split(X, y[:49])


def test_minibatches_are_seeded_cover_everything_and_leave_the_data_alone():
    X, y = np.arange(23.0)[:, None], np.arange(23)
    X0 = X.copy()
    batches = list(minibatches(X, y, batch_size=5, seed=0))
    assert [len(b[0]) for b in batches] == [5, 5, 5, 5, 3]
    assert sorted(np.concatenate([b[1] for b in batches]).tolist()) == list(range(23))
    assert all(np.array_equal(bx[:, 0], by) for bx, by in batches)
    assert np.array_equal(X, X0)
    again = list(minibatches(X, y, batch_size=5, seed=0))
    assert all(np.array_equal(a[1], b[1]) for a, b in zip(batches, again, strict=True))
    ordered = [b[1] for b in minibatches(X, y, batch_size=10, shuffle=False)]
    assert ordered[0].tolist() == list(range(10))
    with pytest.raises(ValueError, match=r"^batch_size: expected an int >= 1, got 0$"):
        next(minibatches(X, y, batch_size=0))
    with pytest.raises(TypeError, match=r"^batch_size: expected an int >= 1, got float 5.0$"):
        next(minibatches(X, y, batch_size=5.0))


def test_standardiser_uses_training_statistics():
    X_train = np.array([[0.0, 1.0, 7.0], [2.0, 3.0, 7.0]])
    s = Standardiser().fit(X_train)
    Z = s.transform(X_train)
    np.testing.assert_allclose(Z.mean(axis=0), 0.0)
    np.testing.assert_allclose(Z.std(axis=0), [1.0, 1.0, 0.0])  # constant column: scale 1
    np.testing.assert_allclose(s.transform([[4.0, 1.0, 8.0]]), [[3.0, -1.0, 1.0]])
    with pytest.raises(RuntimeError, match="fit"):
        Standardiser().transform(X_train)
