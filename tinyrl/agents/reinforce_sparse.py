"""The speed-up of REINFORCE on frame differences: a first layer that skips the zero pixels.

A difference of two Pong frames is zero except where the ball and the paddles moved (about
10 of 1,600 pixels at 40x40), so the first layer's ``Z = X W1 + b`` and its gradient
``dW1 = X^T delta`` only need the rows of W1 of the nonzero pixels:

    Z[i]   = b + sum_{k: X[i, k] != 0} X[i, k] W1[k]          (gather rows of W1)
    dW1[k] = sum_{i: X[i, k] != 0} X[i, k] delta[i]           (scatter into rows of W1)

The same numbers as :meth:`tinyrl.nn.Dense.forward` / ``backward`` up to the order of the
float sums (``tests/agents/test_reinforce_sparse.py`` holds the two together), ~100x fewer
multiplications. :class:`~tinyrl.agents.REINFORCE` uses it when ``config.sparse_input``,
for the small batches of acting (:func:`is_sparse`).
"""

from __future__ import annotations

import numpy as np

__all__ = ["sparse_forward", "sparse_backward", "MAX_DENSITY", "is_sparse"]

MAX_DENSITY = 0.1  # above this fraction of nonzero inputs, BLAS on the dense batch is faster
MAX_ROWS = 512  # the batches of acting; an update's thousands of rows go faster through BLAS


def is_sparse(X) -> bool:
    """Whether X (batch, n_in) is an acting batch (<= MAX_ROWS) with < MAX_DENSITY nonzeros.

    On an update's 5,000 rows the dense path is faster; ``benchmarks/bench_pong.py`` found
    BLAS faster on 64 rows too on the busy course machine (np.nonzero and reduceat cost more
    than the multiplications they save), hence ``sparse_input=False`` by default.
    """
    return len(X) <= MAX_ROWS and np.count_nonzero(X) < MAX_DENSITY * X.size


def _group_starts(keys):
    """Indices where a new run of equal values starts in the sorted 1-d array ``keys``."""
    return np.flatnonzero(np.r_[True, keys[1:] != keys[:-1]])


def sparse_forward(layer, X):
    """``Z = X W + b`` of a Dense ``layer`` from X's nonzero entries; returns (Z, cache).

    X : ndarray of shape (batch, n_in); Z : ndarray of shape (batch, n_out).
    """
    rows, cols = np.nonzero(X)  # row-major: rows sorted
    values = X[rows, cols]  # (nnz,)
    Z = np.empty((len(X), layer.n_out), dtype=layer.dtype)
    Z[:] = layer.b
    if rows.size:
        contributions = layer.W[cols] * values[:, None]  # (nnz, n_out)
        starts = _group_starts(rows)
        Z[rows[starts]] += np.add.reduceat(contributions, starts, axis=0)
    return Z, (rows, cols, values)


def sparse_backward(layer, grad_out, cache) -> None:
    """Set ``layer.dW = X^T grad_out`` and ``layer.db`` from the cache of sparse_forward."""
    rows, cols, values = cache
    np.sum(grad_out, axis=0, out=layer.db)  # (n_out,)
    layer.dW.fill(0.0)
    if rows.size:
        order = np.argsort(cols, kind="stable")
        cols_sorted = cols[order]
        contributions = grad_out[rows[order]] * values[order][:, None]  # (nnz, n_out)
        starts = _group_starts(cols_sorted)
        layer.dW[cols_sorted[starts]] = np.add.reduceat(contributions, starts, axis=0)
