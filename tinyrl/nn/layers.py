"""The layer protocol and the fully connected layer ``Dense``.

Every layer maps a batch ``X`` of shape ``(batch, n_in)`` to ``(batch, n_out)`` in
``forward`` and, in ``backward``, turns ``dC/d(output)`` into ``dC/d(input)``. A layer
keeps what its backward rule needs from the most recent ``forward`` call (its cache), so
``backward`` always differentiates the latest ``forward``.

Gradients are **set, not accumulated**: each ``backward`` call overwrites ``dW`` and ``db``.
Their arrays are allocated once, so ``gradients()`` of a network can be kept and read after
every step.
"""

from __future__ import annotations

import numpy as np

from tinyrl._checks import ArgumentTypeError, check_choice, check_int, check_number

INITIALISERS = ("normal", "glorot", "he", "pytorch")


class Layer:
    """Base class of every layer; on its own, a layer with no parameters.

    Subclasses implement ``forward(X)`` and ``backward(grad_out)``. ``training`` switches
    train-time behaviour (only ``Dropout`` has any); ``name`` is set by the network that
    holds the layer and appears in error messages.
    """

    training = True
    name = "layer"

    def parameters(self) -> dict:
        """Trainable arrays by short name (``{"W": ..., "b": ...}``); empty here."""
        return {}

    def gradients(self) -> dict:
        """Gradients of the last ``backward``, same keys and shapes as ``parameters()``."""
        return {}

    def penalty(self) -> float:
        """The weight penalty ``lambda R(W)`` this layer adds to the cost (0 here)."""
        return 0.0

    def config(self) -> dict:
        """The constructor arguments that rebuild this layer (saved in ``.npz`` files)."""
        return {}

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={v!r}" for k, v in self.config().items())
        return f"{type(self).__name__}({args})"


def _check_batch(X, n_in: int, name: str) -> None:
    """Raise if ``X`` is not a batch of ``n_in``-wide rows, naming the layer.

    Not ``check_finite_array``: this runs on every forward pass, so it looks at the shape only.
    """
    if getattr(X, "ndim", 0) != 2 or X.shape[1] != n_in:
        got = f"shape {X.shape}" if hasattr(X, "shape") else type(X).__name__
        hint = " (a single sample x needs x[None, :])" if getattr(X, "ndim", 0) == 1 else ""
        raise ValueError(
            f"{name} input: expected an array of shape (batch, {n_in}), got {got}{hint}"
        )


class Dense(Layer):
    """Fully connected layer ``z = x W + b`` (batch-first; the lecture's ``w . x + b``).

    Parameters
    ----------
    n_in, n_out : int
        Input and output widths; ``W`` has shape ``(n_in, n_out)``, ``b`` shape ``(n_out,)``.
    init : {"normal", "glorot", "he", "pytorch"}
        Weight initialiser. ``"normal"``: ``W ~ N(0, 1/n_in)`` (Nielsen's improved
        initialisation, good for sigmoid and tanh); ``"glorot"``: uniform on
        ``+-sqrt(6 / (n_in + n_out))``; ``"he"``: ``N(0, 2/n_in)`` (for ReLU). Biases start at
        0, except with ``"pytorch"``: ``W`` and ``b`` uniform on ``+-1/sqrt(n_in)``, the default
        of PyTorch's ``nn.Linear``, so a network can start like a PyTorch one (which matters:
        see ``benchmarks/bench_dqn.py``).
    l1, l2 : float
        Weight penalties (biases are not penalised): the layer adds
        ``l1 * sum|W| + l2/2 * sum W**2`` to the cost and their gradients to ``dW``.
        With a batch-mean loss, Nielsen's ``lambda/n`` is this ``l2``.
    seed : int or None
        Seed of the initialiser; ignored when ``rng`` is given.
    rng : numpy.random.Generator, optional
        Generator to draw the initial weights from (a network shares one among layers).
    dtype : numpy dtype
        ``np.float64`` (default; gradient checks need it) or ``np.float32``.

    Examples
    --------
    >>> layer = Dense(3, 2, seed=0)
    >>> layer.forward(np.ones((4, 3))).shape
    (4, 2)
    """

    def __init__(
        self, n_in, n_out, *, init="normal", l1=0.0, l2=0.0, seed=None, rng=None, dtype=np.float64
    ):
        n_in, n_out = check_int("n_in", n_in, low=1), check_int("n_out", n_out, low=1)
        self.init = check_choice("init", init, INITIALISERS)
        self.l1, self.l2 = check_number("l1", l1, low=0), check_number("l2", l2, low=0)
        self.dtype = np.dtype(dtype)
        if self.dtype not in (np.float32, np.float64):
            raise ArgumentTypeError(f"dtype: expected float32 or float64, got {self.dtype}")
        self.n_in, self.n_out = n_in, n_out
        rng = np.random.default_rng(seed) if rng is None else rng
        if init in ("glorot", "pytorch"):
            limit = np.sqrt(6.0 / (n_in + n_out)) if init == "glorot" else 1.0 / np.sqrt(n_in)
            W = rng.uniform(-limit, limit, size=(n_in, n_out))
        else:
            variance = (2.0 if init == "he" else 1.0) / n_in
            W = rng.normal(0.0, np.sqrt(variance), size=(n_in, n_out))
        self.W = W.astype(self.dtype)  # (n_in, n_out)
        b = rng.uniform(-limit, limit, size=n_out) if init == "pytorch" else np.zeros(n_out)
        self.b = b.astype(self.dtype)  # (n_out,)
        self.dW = np.zeros_like(self.W)
        self.db = np.zeros_like(self.b)
        self._x = None

    def forward(self, X):
        """``Z = X W + b``.

        Parameters
        ----------
        X : ndarray of shape (batch, n_in)

        Returns
        -------
        Z : ndarray of shape (batch, n_out)
        """
        _check_batch(X, self.n_in, self.name)
        self._x = X  # cached for dW = x^T delta
        Z = X @ self.W  # (batch, n_out)
        Z += self.b
        return Z

    def backward(self, grad_out, *, input_grad=True):
        """Backprop through ``z = x W + b`` (the lecture's delta rule, batch-first).

        With ``delta = dC/dz`` of shape ``(batch, n_out)``:
        ``dC/dW = x^T delta``, ``dC/db = sum_batch delta``, ``dC/dx = delta W^T``;
        penalties add ``l1 sign(W) + l2 W`` to ``dC/dW``.

        Parameters
        ----------
        grad_out : ndarray of shape (batch, n_out)
            ``dC/dz`` for the batch of the last ``forward``.
        input_grad : bool
            Compute ``dC/dx``; a network's first layer skips it during training.

        Returns
        -------
        grad_in : ndarray of shape (batch, n_in), or None when ``input_grad`` is False
        """
        if self._x is None:
            raise RuntimeError(f"{self.name}.backward called before forward")
        np.dot(self._x.T, grad_out, out=self.dW)  # (n_in, n_out), no temporary
        np.sum(grad_out, axis=0, out=self.db)  # (n_out,)
        if self.l2:
            self.dW += self.l2 * self.W  # d/dW of l2/2 * sum W^2
        if self.l1:
            self.dW += self.l1 * np.sign(self.W)  # d/dW of l1 * sum |W|
        return grad_out @ self.W.T if input_grad else None  # (batch, n_in)

    def penalty(self) -> float:
        """``l1 * sum|W| + l2/2 * sum W**2`` (the lecture's ``lambda R(W)``)."""
        total = 0.0
        if self.l1:
            total += self.l1 * float(np.abs(self.W).sum())
        if self.l2:
            total += 0.5 * self.l2 * float(np.vdot(self.W, self.W))
        return total

    def parameters(self) -> dict:
        return {"W": self.W, "b": self.b}

    def gradients(self) -> dict:
        return {"W": self.dW, "b": self.db}

    def config(self) -> dict:
        return {
            "n_in": self.n_in,
            "n_out": self.n_out,
            "init": self.init,
            "l1": self.l1,
            "l2": self.l2,
            "dtype": self.dtype.name,
        }
