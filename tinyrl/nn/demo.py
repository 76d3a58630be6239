"""The lecture's digit classifier, end to end: what ``tinyrl digits`` runs.

A sigmoid network ``64 - hidden - 10``, by default 64-15-10: the lecture's 784-15-10 (15
hidden units) on the shipped 8x8 digits, with the lecture's squared error, trained by plain
SGD as in Nielsen's ``network.py``: minibatches of 10, learning rate 3.0, 30 epochs; 1400
training and 397 test images. As in Nielsen's book the test images are also measured after
every epoch, for the progress bar and the history only: nothing is chosen on them.
"""

from __future__ import annotations

from dataclasses import dataclass

from tinyrl.nn import optim
from tinyrl.nn.data import load_digits, train_val_test_split
from tinyrl.nn.network import MLP
from tinyrl.nn.training import FitHistory

N_TEST = 397  # 1797 images: 1400 to train on, 397 to test on


@dataclass
class DigitsResult:
    """The trained network, its per-epoch history and its accuracy on the test images."""

    net: MLP
    history: FitHistory
    test_accuracy: float
    n_train: int
    n_test: int


def train_digits(*, epochs=30, hidden=15, seed=0, lr=3.0, batch_size=10, verbose=1):
    """Train the sigmoid MLP ``64-hidden-10`` on the digits with SGD and test it.

    Parameters
    ----------
    epochs, hidden, batch_size : int
        ``hidden`` is 15 by default, the lecture's hidden layer.
    seed : int
        Seeds the split, the initial weights and the minibatch order.
    lr : float
        SGD learning rate (3.0, the lecture's value for the squared error).
    verbose : int
        1 shows a progress bar.

    Returns
    -------
    DigitsResult
    """
    X, y = load_digits()
    parts = train_val_test_split(X, y, test=N_TEST, seed=seed)
    (X_train, y_train), (X_test, y_test) = parts.train, parts.test
    net = MLP([64, hidden, 10], activation="sigmoid", output_activation="sigmoid", seed=seed)
    history = net.fit(
        X_train,
        y_train,
        epochs=epochs,
        batch_size=batch_size,
        optimizer=optim.SGD(lr=lr),
        loss="quadratic",
        validation_data=(X_test, y_test),
        verbose=verbose,
        seed=seed,
    )
    return DigitsResult(net, history, net.accuracy(X_test, y_test), len(X_train), len(X_test))
