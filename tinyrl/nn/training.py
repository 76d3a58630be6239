"""The training loop: minibatch gradient descent over epochs, with a history.

Each epoch shuffles the sample indices (seeded), takes one ``net.train_step`` per
minibatch (forward, backprop, optimiser update), then measures the loss and accuracy on
the whole training set and on the validation set in eval mode (no dropout).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from tqdm import tqdm  # a text bar: it renders offline and in a saved notebook

from tinyrl._checks import ArgumentTypeError, check_finite_array, check_int, fail
from tinyrl.nn import losses as losses_module
from tinyrl.nn.activations import Sigmoid, Softmax
from tinyrl.nn.data import minibatches, one_hot
from tinyrl.nn.optim import SGD, Optimizer


@dataclass
class FitHistory:
    """What ``fit`` returns: per-epoch measurements (lists of floats, one entry per epoch).

    Losses are the data loss ``E`` alone (no weight penalty), so runs with and without
    L1/L2 compare directly. Accuracies are empty lists for non-classification targets,
    validation lists empty without ``validation_data``.
    """

    train_loss: list = field(default_factory=list)
    train_accuracy: list = field(default_factory=list)
    val_loss: list = field(default_factory=list)
    val_accuracy: list = field(default_factory=list)

    @property
    def epochs(self) -> int:
        """Number of completed epochs."""
        return len(self.train_loss)


def _targets(net, y, loss, what):
    """``(Y, labels)``: targets of shape (n, n_out) in the net's dtype, and the integer
    labels when the task is classification (else None)."""
    y = np.asarray(y)
    if y.ndim == 1 and np.issubdtype(y.dtype, np.integer):
        if not loss.classification:
            raise ValueError(
                f"{what}: expected targets of shape (n, {net.n_out}) for loss "
                f"{loss.name!r}, got integer labels of shape {y.shape}"
            )
        return one_hot(y, net.n_out).astype(net.dtype), y  # checks labels in [0, n_out)
    if y.ndim != 2 or y.shape[1] != net.n_out:
        raise ValueError(
            f"{what}: expected integer labels of shape (n,) or targets of shape "
            f"(n, {net.n_out}), got shape {y.shape} and dtype {y.dtype}"
        )
    labels = np.argmax(y, axis=1) if loss.classification and net.n_out > 1 else None
    return check_finite_array(what, y, dtype=net.dtype), labels


def _measure(net, X, Y, labels, loss):
    """Loss and accuracy (or None) of the network on the whole of X, in eval mode."""
    out = net.forward(X)  # (n, n_out)
    accuracy = None if labels is None else float(np.mean(np.argmax(out, axis=1) == labels))
    return loss.value(out, Y), accuracy


def fit(
    net,
    X,
    y,
    *,
    epochs=30,
    batch_size=10,
    optimizer=None,
    loss="cross_entropy",
    validation_data=None,
    verbose=1,
    seed=None,
    clip_norm=None,
):
    """Train ``net`` by minibatch gradient descent; returns a ``FitHistory``.

    Parameters
    ----------
    net : Sequential
    X : ndarray of shape (n, n_in)
    y : ndarray of int of shape (n,), or ndarray of shape (n, n_out)
        Class labels (turned into one-hot targets; labels must be in [0, n_out)) or
        targets. Classification (labels, or one-hot with a classification loss) also
        records accuracy.
    epochs : int
    batch_size : int
        Minibatch size (the last minibatch of an epoch may be smaller).
    optimizer : optim.Optimizer, optional
        Default ``optim.SGD(lr=0.1)``.
    loss : str or losses.Loss
        Default ``"cross_entropy"`` (softmax on the logits of a linear output layer).
        For the lecture's sigmoid output use ``"quadratic"``.
    validation_data : tuple (X_val, y_val), optional
        Measured after every epoch (e.g. to watch overfitting).
    verbose : int
        1 shows a tqdm progress bar (on stderr), 0 nothing.
    seed : int or None
        Seed of the minibatch order; dropout masks come from the layers' own generators.
    clip_norm : float, optional
        Clip the global gradient norm of each step to this value.

    Returns
    -------
    FitHistory

    Raises
    ------
    ValueError
        If an argument is out of range, or ``X``, ``y`` or ``validation_data`` holds NaN
        or infinity (the message names the argument and the index of the first one).
    FloatingPointError
        If the training loss becomes NaN or infinite (names the epoch; usually the
        learning rate is too high).
    """
    loss = losses_module.get(loss)
    optimizer = SGD(lr=0.1) if optimizer is None else optimizer
    if not isinstance(optimizer, Optimizer):
        fail(
            "optimizer",
            "an optim.Optimizer, e.g. optim.SGD(lr=3.0)",
            optimizer,
            error=ArgumentTypeError,
        )
    epochs = check_int("epochs", epochs, low=1)
    batch_size = check_int("batch_size", batch_size, low=1)
    if loss.name in ("cross_entropy", "binary_cross_entropy") and isinstance(
        net.layers[-1], (Softmax, Sigmoid)
    ):
        raise ValueError(
            f"loss: expected 'quadratic' or 'huber' for a network that ends in "
            f"{type(net.layers[-1]).__name__} ({loss.name!r} takes logits: build "
            f"the network with output_activation='identity'), got {loss.name!r}"
        )
    # Checked before training: one NaN input would only show up as a NaN loss much later.
    X = check_finite_array("X", X, shape=(None, net.n_in), dtype=net.dtype)
    Y, labels = _targets(net, y, loss, "y")
    if len(Y) != len(X):
        raise ValueError(f"y: expected {len(X)} rows like X, got {len(Y)}")
    if validation_data is not None:
        X_val = check_finite_array(
            "validation_data[0]", validation_data[0], shape=(None, net.n_in), dtype=net.dtype
        )
        Y_val, labels_val = _targets(net, validation_data[1], loss, "validation_data[1]")
        if len(Y_val) != len(X_val):
            raise ValueError(
                f"validation_data[1]: expected {len(X_val)} rows like "
                f"validation_data[0], got {len(Y_val)}"
            )

    rng = np.random.default_rng(seed)
    history = FitHistory()
    was_training = net.training
    bar = tqdm(range(1, epochs + 1), desc="training", unit="epoch", disable=not verbose)
    try:
        for epoch in bar:
            net.train()
            # Overflow is caught below with a clearer message than NumPy's warning.
            with np.errstate(over="ignore", invalid="ignore"):
                for X_batch, Y_batch in minibatches(X, Y, batch_size=batch_size, rng=rng):
                    net.train_step(
                        X_batch, Y_batch, loss=loss, optimizer=optimizer, clip_norm=clip_norm
                    )
                net.eval()
                train_loss, train_acc = _measure(net, X, Y, labels, loss)
            if not np.isfinite(train_loss):
                raise FloatingPointError(
                    f"the training loss became {train_loss} at epoch {epoch} of {epochs}; "
                    f"the learning rate may be too high (optimizer={optimizer!r})"
                )
            history.train_loss.append(train_loss)
            postfix = {"loss": f"{train_loss:.4f}"}
            if train_acc is not None:
                history.train_accuracy.append(train_acc)
            if validation_data is not None:
                val_loss, val_acc = _measure(net, X_val, Y_val, labels_val, loss)
                history.val_loss.append(val_loss)
                postfix["val_loss"] = f"{val_loss:.4f}"
                if val_acc is not None:
                    history.val_accuracy.append(val_acc)
                    postfix["val_acc"] = f"{val_acc:.3f}"
            bar.set_postfix(postfix, refresh=False)  # redrawn at most every 0.1 s
    finally:
        bar.close()
        net.train(was_training)
    return history
