"""tinyrl.nn: neural networks from scratch in NumPy, in the order of the lectures.

1. ``Perceptron`` and ``nand_perceptron()`` (weights -2, -2, bias 3), the perceptron rule,
   logic gates (``GATES``), a NAND circuit for XOR and a half adder.
2. Layers ``Dense`` and activations ``Step``, ``Sigmoid``, ``Tanh``, ``ReLU``, ``Softmax``,
   ``Identity``; networks ``Sequential`` and ``MLP`` with backprop, ``fit`` (which returns a
   ``FitHistory``) and ``save``/``load`` (``serialization``: checked ``.npz`` files).
3. ``losses`` (quadratic, cross-entropy, binary cross-entropy, Huber), ``optim`` (the update
   rules as plain functions, ``sgd_update`` ... ``adam_update``, and the in-place optimisers
   SGD with momentum and Nesterov, RMSprop, Adam; gradient clipping), ``gradcheck``.
4. Against overfitting: ``Dropout`` and the L1/L2 penalties of ``Dense``/``MLP``.
5. Data: ``load_digits``, ``load_mnist``, ``one_hot``, ``train_val_test_split``,
   ``minibatches``, ``Standardiser``.

Conventions: arrays are batch-first ``(batch, features)``, float64 unless ``dtype=np.float32``;
``backward`` sets (does not accumulate) gradients and returns ``dC/dX``.

>>> from tinyrl.nn import MLP, optim, load_digits
>>> X, y = load_digits()
>>> net = MLP([64, 30, 10], activation="sigmoid", seed=0)
>>> net.forward(X[:2]).shape
(2, 10)
"""

from tinyrl.nn import losses, optim, serialization
from tinyrl.nn.activations import Identity, ReLU, Sigmoid, Softmax, Step, Tanh
from tinyrl.nn.data import (
    Standardiser,
    load_digits,
    load_mnist,
    minibatches,
    one_hot,
    read_idx,
    train_val_test_split,
)
from tinyrl.nn.dropout import Dropout
from tinyrl.nn.gradient_check import gradcheck, numerical_gradient
from tinyrl.nn.layers import Dense, Layer
from tinyrl.nn.network import MLP, Sequential
from tinyrl.nn.perceptron import (
    GATES,
    Perceptron,
    half_adder,
    nand_perceptron,
    truth_table,
    xor_circuit,
)
from tinyrl.nn.training import FitHistory

__all__ = [
    "Perceptron",
    "nand_perceptron",
    "GATES",
    "truth_table",
    "xor_circuit",
    "half_adder",
    "Layer",
    "Dense",
    "Identity",
    "Step",
    "Sigmoid",
    "Tanh",
    "ReLU",
    "Softmax",
    "Dropout",
    "Sequential",
    "MLP",
    "FitHistory",
    "losses",
    "optim",
    "serialization",
    "gradcheck",
    "numerical_gradient",
    "load_digits",
    "load_mnist",
    "read_idx",
    "one_hot",
    "train_val_test_split",
    "minibatches",
    "Standardiser",
]
