"""Data sets and data utilities for the neural-net lectures.

- ``load_digits()``: the 8x8 handwritten digits shipped with tinyrl (UCI "Optical
  Recognition of Handwritten Digits", E. Alpaydin and C. Kaynak, CC BY 4.0; see
  ``tinyrl/data/README.md``): the offline stand-in for the lecture's 28x28 MNIST.
- ``load_mnist(directory)`` / ``read_idx(path)``: MNIST's IDX files a user already has.
- ``one_hot``, ``train_val_test_split``, ``minibatches`` (seeded; never shuffles the
  caller's arrays) and ``Standardiser``.
"""

from __future__ import annotations

import gzip
import importlib.resources
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from tinyrl._checks import check_choice, check_int, check_number


def one_hot(labels, n_classes=None):
    """Integer labels as one-hot rows (the lecture's ``y(x)``: a 1 at the true digit).

    Parameters
    ----------
    labels : array_like of int, shape (batch,)
    n_classes : int, optional
        Number of classes; default ``max(labels) + 1``.

    Returns
    -------
    Y : ndarray of shape (batch, n_classes), float64

    >>> one_hot([2, 0], 3)
    array([[0., 0., 1.],
           [1., 0., 0.]])
    """
    labels = np.asarray(labels)
    if labels.ndim != 1 or not (np.issubdtype(labels.dtype, np.integer) or labels.size == 0):
        raise ValueError(
            "labels: expected a 1-D array of integer class labels, got "
            f"shape {labels.shape} and dtype {labels.dtype}"
        )
    if n_classes is None:
        n_classes = int(labels.max()) + 1 if labels.size else 0
    if labels.size and (labels.min() < 0 or labels.max() >= n_classes):
        raise ValueError(
            f"labels: expected labels in [0, {n_classes}) (one per output unit), "
            f"got values from {labels.min()} to {labels.max()}"
        )
    Y = np.zeros((labels.size, n_classes))
    Y[np.arange(labels.size), labels] = 1.0
    return Y


def load_digits():
    """The 1797 shipped 8x8 digit images, pixels scaled to [0, 1].

    Returns
    -------
    X : ndarray of shape (1797, 64), float64
        Row-major 8x8 images (``X[i].reshape(8, 8)``), intensities 0..16 divided by 16.
    y : ndarray of shape (1797,), int64
        The digit 0..9 of each image.
    """
    source = importlib.resources.files("tinyrl.data").joinpath("digits.csv.gz")
    with source.open("rb") as raw, gzip.open(raw, "rt") as text:
        table = np.loadtxt(text, delimiter=",", dtype=np.int64)  # (1797, 65)
    return table[:, :64] / 16.0, table[:, 64]


_IDX_DTYPES = {0x08: ">u1", 0x09: ">i1", 0x0B: ">i2", 0x0C: ">i4", 0x0D: ">f4", 0x0E: ">f8"}


def read_idx(path):
    """Read one IDX file (MNIST's format), gzip-compressed or not.

    The header is two zero bytes, a type code, the number of dimensions ``d``, then ``d``
    big-endian uint32 sizes; the data follow, big-endian, in C order.

    Returns
    -------
    ndarray with the shape stored in the file (e.g. ``(60000, 28, 28)`` uint8)
    """
    path = Path(path)
    with path.open("rb") as f:
        compressed = f.read(2) == b"\x1f\x8b"
    with gzip.open(path, "rb") if compressed else path.open("rb") as f:
        content = f.read()
    if len(content) < 4 or content[:2] != b"\x00\x00" or content[2] not in _IDX_DTYPES:
        raise ValueError(
            f"{path}: expected an IDX file (magic bytes 00 00 <type> <ndim>), got {content[:4]!r}"
        )
    ndim = content[3]
    shape = tuple(int(s) for s in np.frombuffer(content, ">u4", count=ndim, offset=4))
    dtype = np.dtype(_IDX_DTYPES[content[2]])
    expected = 4 + 4 * ndim + int(np.prod(shape)) * dtype.itemsize
    if len(content) != expected:
        raise ValueError(
            f"{path}: expected {expected} bytes for the shape {shape} its header "
            f"announces, got {len(content)} bytes"
        )
    data = np.frombuffer(content, dtype, offset=4 + 4 * ndim).reshape(shape)
    return data.astype(dtype.newbyteorder("="))


def load_mnist(directory, kind="train"):
    """MNIST from the standard IDX files in ``directory`` (gzipped or not).

    Parameters
    ----------
    directory : str or Path
        Folder holding ``train-images-idx3-ubyte[.gz]``, ``train-labels-idx1-ubyte[.gz]``
        (``kind="train"``) or the ``t10k-`` pair (``kind="test"``).
    kind : {"train", "test"}

    Returns
    -------
    X : ndarray of shape (n, 784), float64 in [0, 1]
        The lecture's 28 x 28 = 784 inputs, intensities 0..255 divided by 255.
    y : ndarray of shape (n,), int64
    """
    prefix = {"train": "train", "test": "t10k"}[check_choice("kind", kind, ("train", "test"))]
    arrays = []
    for part in ("images-idx3-ubyte", "labels-idx1-ubyte"):
        candidates = [Path(directory) / f"{prefix}-{part}{ext}" for ext in ("", ".gz")]
        found = [c for c in candidates if c.exists()]
        if not found:
            raise FileNotFoundError(f"no {prefix}-{part}[.gz] in {directory}")
        arrays.append(read_idx(found[0]))
    images, labels = arrays
    if images.shape[0] != labels.shape[0]:
        raise ValueError(
            f"{directory}: expected a label per image, got {labels.shape[0]} labels "
            f"for {images.shape[0]} images"
        )
    return images.reshape(len(images), -1) / 255.0, labels.astype(np.int64)


@dataclass(frozen=True)
class Split:
    """Train, validation and test parts, each a pair ``(X, y)``."""

    train: tuple
    val: tuple
    test: tuple


def _count(size, n, name):
    """A part size given as a fraction of ``n`` (a float in [0, 1)) or a count (an int)."""
    if isinstance(size, (float, np.floating)):
        return int(round(check_number(name, size, low=0, high=1, high_open=True) * n))
    return check_int(name, size, low=0, high=n)


def train_val_test_split(X, y, *, val=0.0, test=0.2, seed=None):
    """Shuffle the indices once (seeded) and cut them into train, validation and test.

    Parameters
    ----------
    X : ndarray of shape (n, ...)
    y : ndarray of shape (n, ...)
    val, test : float or int
        Fraction of ``n`` or number of samples in the validation and test parts.
    seed : int or None

    Returns
    -------
    Split with ``.train``, ``.val``, ``.test`` each ``(X_part, y_part)`` (copies).

    >>> X, y = load_digits()
    >>> parts = train_val_test_split(X, y, test=397, seed=0)
    >>> len(parts.train[0]), len(parts.test[0])
    (1400, 397)
    """
    X, y = np.asarray(X), np.asarray(y)
    if len(X) != len(y):
        raise ValueError(f"y: expected {len(X)} rows like X, got {len(y)}")
    n = len(X)
    n_val, n_test = _count(val, n, "val"), _count(test, n, "test")
    if n_val + n_test > n:
        raise ValueError(
            f"val + test: expected at most the {n} samples, got "
            f"{n_val} + {n_test} = {n_val + n_test}"
        )
    order = np.random.default_rng(seed).permutation(n)
    test_idx, val_idx = order[:n_test], order[n_test : n_test + n_val]
    train_idx = order[n_test + n_val :]
    return Split(*((X[i], y[i]) for i in (train_idx, val_idx, test_idx)))


def minibatches(X, y=None, *, batch_size, seed=None, rng=None, shuffle=True):
    """Yield minibatches ``(X_batch, y_batch)`` that cover the data once (one epoch).

    The order comes from ``rng.permutation(n)``; the caller's arrays are never shuffled
    in place (each batch is a fresh copy by fancy indexing). The last batch may be smaller.

    Parameters
    ----------
    X : ndarray of shape (n, ...)
    y : ndarray of shape (n, ...), optional
    batch_size : int
    seed : int or None
        Seed of the shuffle; ignored when ``rng`` is given.
    rng : numpy.random.Generator, optional
    shuffle : bool

    Yields
    ------
    (X_batch, y_batch) with ``X_batch`` of shape (<= batch_size, ...); ``y_batch`` is None
    when ``y`` is None.
    """
    batch_size = check_int("batch_size", batch_size, low=1)
    n = len(X)
    if y is not None and len(y) != n:
        raise ValueError(f"y: expected {n} rows like X, got {len(y)}")
    if shuffle:
        order = (np.random.default_rng(seed) if rng is None else rng).permutation(n)
    else:
        order = np.arange(n)
    for start in range(0, n, batch_size):
        idx = order[start : start + batch_size]
        yield X[idx], (None if y is None else y[idx])


class Standardiser:
    """Scale features to mean 0 and standard deviation 1, using training statistics only.

    Constant features (e.g. the always-blank corner pixels of the digits) keep scale 1.

    >>> s = Standardiser().fit(np.array([[0.0, 5.0], [2.0, 5.0]]))
    >>> s.transform(np.array([[1.0, 5.0], [3.0, 6.0]]))
    array([[0., 0.],
           [2., 1.]])
    """

    def fit(self, X):
        """Learn ``mean_`` and ``scale_`` (each shape ``(n_features,)``) from X (n, n_features)."""
        X = np.asarray(X, dtype=float)
        self.mean_ = X.mean(axis=0)
        std = X.std(axis=0)
        self.scale_ = np.where(std > 0, std, 1.0)
        return self

    def transform(self, X):
        """``(X - mean_) / scale_``, a new array of the same shape."""
        if not hasattr(self, "mean_"):
            raise RuntimeError("call Standardiser.fit(X_train) before transform")
        return (np.asarray(X, dtype=float) - self.mean_) / self.scale_

    def fit_transform(self, X):
        """``fit(X)`` then ``transform(X)``."""
        return self.fit(X).transform(X)
