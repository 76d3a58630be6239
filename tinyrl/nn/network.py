"""Networks: ``Sequential`` (a stack of layers) and ``MLP`` (built from layer widths).

Forward runs the layers in order; backward (backpropagation) runs their backward rules in
reverse order, each turning ``dC/d(its output)`` into ``dC/d(its input)`` and setting its
parameter gradients on the way (set, not accumulated: one ``backward`` per ``forward``).

Parameters and gradients are dicts keyed ``"<layer>.<array>"``, e.g. ``"dense0.W"``,
``"dense0.b"``, ``"dense1.W"``; the arrays are the live ones (an optimiser updates them in
place, and the gradient arrays are reused by every ``backward``).
"""

from __future__ import annotations

import copy

import numpy as np

from tinyrl._checks import ArgumentTypeError, check_int, check_number, fail
from tinyrl.nn import serialization, training
from tinyrl.nn.activations import get_activation
from tinyrl.nn.data import one_hot
from tinyrl.nn.dropout import Dropout
from tinyrl.nn.layers import Dense, Layer
from tinyrl.nn.optim import clip_grad_norm


class Sequential:
    """A feed-forward network: layers applied one after the other.

    Parameters
    ----------
    layers : list of Layer
        E.g. ``[Dense(64, 30), Sigmoid(), Dense(30, 10)]``. Consecutive ``Dense`` widths
        must match. Layers are named ``dense0``, ``sigmoid0``, ``dense1``, ... in order.

    Examples
    --------
    >>> from tinyrl.nn import Dense, ReLU
    >>> net = Sequential([Dense(2, 3, seed=0), ReLU(), Dense(3, 1, seed=1)])
    >>> net.forward(np.zeros((5, 2))).shape
    (5, 1)
    >>> sorted(net.parameters())
    ['dense0.W', 'dense0.b', 'dense1.W', 'dense1.b']
    """

    def __init__(self, layers):
        layers = list(layers)
        if not layers or not all(isinstance(layer, Layer) for layer in layers):
            fail("layers", "a non-empty list of Layer objects", layers, error=ArgumentTypeError)
        counts: dict = {}
        for layer in layers:
            kind = type(layer).__name__.lower()
            layer.name = f"{kind}{counts.get(kind, 0)}"
            counts[kind] = counts.get(kind, 0) + 1
        dense = [layer for layer in layers if isinstance(layer, Dense)]
        if not dense:
            self.dtype = np.dtype(np.float64)
        elif len({d.dtype for d in dense}) > 1:
            raise ArgumentTypeError(
                f"layers: expected Dense layers of one dtype, got {[d.dtype.name for d in dense]}"
            )
        else:
            self.dtype = dense[0].dtype
        for before, after in zip(dense, dense[1:], strict=False):
            if before.n_out != after.n_in:
                raise ValueError(
                    f"layers: expected {after.name} to take the {before.n_out} "
                    f"outputs of {before.name}, got n_in={after.n_in}"
                )
        self.layers = layers
        self._params = {
            f"{layer.name}.{k}": v for layer in layers for k, v in layer.parameters().items()
        }
        self._grads = {
            f"{layer.name}.{k}": v for layer in layers for k, v in layer.gradients().items()
        }
        self._first_is_dense = isinstance(layers[0], Dense)
        self.training = True

    @property
    def n_in(self):
        """Input width (of the first Dense layer)."""
        return next(layer.n_in for layer in self.layers if isinstance(layer, Dense))

    @property
    def n_out(self):
        """Output width (of the last Dense layer)."""
        return next(layer.n_out for layer in reversed(self.layers) if isinstance(layer, Dense))

    # -- forward and backward ---------------------------------------------------------
    def forward(self, X):
        """The network's output for a batch (and the caches that ``backward`` uses).

        Parameters
        ----------
        X : ndarray of shape (batch, n_in)
            Cast to the network's dtype if needed.

        Returns
        -------
        ndarray of shape (batch, n_out), a new array
        """
        if getattr(X, "dtype", None) != self.dtype:
            X = np.asarray(X, dtype=self.dtype)
        for layer in self.layers:
            X = layer.forward(X)
        return X

    def backward(self, grad_out, *, input_grad=True):
        """Backpropagate ``dC/d(output)`` through every layer, last to first.

        Sets each layer's parameter gradients (see ``gradients()``), overwriting those of
        the previous call; differentiates the most recent ``forward``.

        Parameters
        ----------
        grad_out : ndarray of shape (batch, n_out)
            Gradient of the cost with respect to the network output, e.g.
            ``loss.gradient(net.forward(X), y)``.
        input_grad : bool
            Also return ``dC/dX``; ``False`` skips its computation (the training loop).

        Returns
        -------
        ndarray of shape (batch, n_in), or None if ``input_grad`` is False
        """
        grad = np.asarray(grad_out, dtype=self.dtype)
        for layer in self.layers[:0:-1]:  # last to second
            grad = layer.backward(grad)
        if self._first_is_dense:
            return self.layers[0].backward(grad, input_grad=input_grad)
        grad = self.layers[0].backward(grad)
        return grad if input_grad else None

    def penalty(self) -> float:
        """``lambda R(W)``: the sum of every layer's L1/L2 weight penalty."""
        return sum(layer.penalty() for layer in self.layers)

    def train_step(self, X, y, *, loss, optimizer, clip_norm=None) -> float:
        """One step of gradient descent on a minibatch: forward, backward, update.

        Parameters
        ----------
        X : ndarray of shape (batch, n_in)
        y : ndarray of shape (batch, n_out), or integer labels of shape (batch,)
        loss : losses.Loss
        optimizer : optim.Optimizer
        clip_norm : float, optional
            Clip the global gradient norm to this value before the update.

        Returns
        -------
        float
            The minibatch loss before the update (without the weight penalty).
        """
        value, grad = loss.value_and_gradient(self.forward(X), y)
        self.backward(grad, input_grad=False)
        if clip_norm is not None:
            clip_grad_norm(self._grads, clip_norm)
        optimizer.step(self._params, self._grads)
        return value

    def fit(self, X, y, **kwargs):
        """Train with minibatch gradient descent; see ``tinyrl.nn.training.fit``.

        Returns a ``FitHistory`` of training/validation loss and accuracy per epoch.
        """
        return training.fit(self, X, y, **kwargs)

    # -- modes and predictions --------------------------------------------------------
    def train(self, mode=True):
        """Switch to training mode (dropout active), or eval mode with ``mode=False``."""
        self.training = bool(mode)
        for layer in self.layers:
            layer.training = self.training
        return self

    def eval(self):
        """Switch to eval mode: dropout off. Returns the network."""
        return self.train(False)

    def predict(self, X):
        """The output in eval mode (no dropout), whatever the current mode.

        Parameters
        ----------
        X : ndarray of shape (batch, n_in)

        Returns
        -------
        ndarray of shape (batch, n_out): scores, probabilities or Q-values, as the output
        layer gives them. ``predict_classes`` gives the argmax.
        """
        was_training = self.training
        self.eval()
        try:
            return self.forward(X)
        finally:
            self.train(was_training)

    def predict_classes(self, X):
        """``argmax`` of ``predict(X)`` per row: ndarray of shape (batch,), int."""
        return np.argmax(self.predict(X), axis=1)

    def accuracy(self, X, y) -> float:
        """Fraction of rows whose predicted class equals ``y`` (labels or one-hot rows)."""
        y = np.asarray(y)
        labels = np.argmax(y, axis=1) if y.ndim == 2 else y
        one_hot(labels, self.n_out)  # validates the label range
        return float(np.mean(self.predict_classes(X) == labels))

    # -- parameters, copies, files ----------------------------------------------------
    def parameters(self) -> dict:
        """The trainable arrays by name (``"dense0.W"`` of shape (n_in, n_out), ...)."""
        return dict(self._params)

    def gradients(self) -> dict:
        """The gradients set by the last ``backward``, same names and shapes."""
        return dict(self._grads)

    def set_parameters(self, params: dict, *, tau=1.0) -> None:
        """Copy ``params`` into this network's arrays in place.

        With ``tau < 1`` blend instead (Polyak averaging, for soft target networks):
        ``w <- tau * w_new + (1 - tau) * w``.
        """
        tau = check_number("tau", tau, low=0, high=1, low_open=True)
        missing = sorted(set(self._params) - set(params))
        if missing:
            raise ValueError(f"params: expected the keys {sorted(self._params)}, got no {missing}")
        for name, p in self._params.items():
            source = np.asarray(params[name])
            if source.shape != p.shape:
                raise ValueError(
                    f"params[{name!r}]: expected shape {p.shape}, got shape {source.shape}"
                )
            if tau == 1.0:
                np.copyto(p, source)
            else:
                p *= 1.0 - tau
                p += tau * source

    def load_parameters_from(self, other: Sequential, *, tau=1.0) -> None:
        """``set_parameters(other.parameters(), tau=tau)``: e.g. refresh a target network."""
        self.set_parameters(other.parameters(), tau=tau)

    def copy(self) -> Sequential:
        """A deep copy sharing no arrays with this network (e.g. a DQN target network)."""
        return copy.deepcopy(self)

    def architecture(self) -> list:
        """The layers as ``[{"type": "Dense", "n_in": 64, ...}, {"type": "Sigmoid"}, ...]``."""
        return [{"type": type(layer).__name__, **layer.config()} for layer in self.layers]

    def save(self, path) -> None:
        """Save architecture and parameters to a ``.npz`` file (no pickle inside)."""
        serialization.save_npz(
            path, self._params, self.architecture(), key=serialization.ARCHITECTURE_KEY
        )

    @classmethod
    def load(cls, path, *, seed=None):
        """A network saved by ``save``, read with ``allow_pickle=False``.

        ``seed`` seeds the masks of any Dropout layer (masks are not saved). A file that is
        not such a network (damaged, other arrays, NaN weights, ...) raises one
        ``ValueError`` naming the file and what is wrong (see ``tinyrl.nn.serialization``).
        """
        arrays, architecture = serialization.load_npz(path, key=serialization.ARCHITECTURE_KEY)
        layers = serialization.build_layers(path, architecture, rng=np.random.default_rng(seed))
        net = cls.__new__(cls)
        try:
            Sequential.__init__(net, layers)
        except ValueError as error:  # widths or dtypes that do not fit
            serialization.bad_file(path, "layers that fit together", str(error))
        net.set_parameters(serialization.check_parameters(path, arrays, net._params))
        return net

    def __repr__(self):
        inner = ", ".join(repr(layer) for layer in self.layers)
        return f"{type(self).__name__}([{inner}])"


class MLP(Sequential):
    """A multilayer perceptron from its layer widths, e.g. the lecture's 784-15-10.

    ``MLP([64, 30, 10])`` is ``Dense(64, 30), activation, Dense(30, 10), output_activation``
    (with ``Dropout(dropout)`` after each hidden activation when ``dropout > 0``).

    Parameters
    ----------
    sizes : list of int
        Widths from input to output, at least two (also accepted as ``layers=``).
    activation : str
        Hidden activation: ``"sigmoid"`` (the lecture's), ``"tanh"``, ``"relu"``, ...
    output_activation : str
        Default ``"identity"``: a **linear output** (logits or Q-values), which is what
        ``losses.cross_entropy``, ``losses.binary_cross_entropy`` and a DQN expect. The
        lecture's all-sigmoid network with squared error is
        ``MLP(sizes, output_activation="sigmoid")`` with ``loss="quadratic"``.
    init : {"normal", "glorot", "he", "pytorch"}, optional
        Weight initialiser of every Dense layer; default ``"he"`` for ReLU, else
        ``"normal"`` (N(0, 1/n_in)).
    dropout : float
        Drop probability of the Dropout after each hidden layer (0: none).
    l1, l2 : float
        Weight penalties of every Dense layer (see ``Dense``).
    seed : int or None
        Seeds the initial weights and the dropout masks: same seed, same network.
    dtype : np.float64 or np.float32

    Examples
    --------
    >>> net = MLP([64, 30, 10], activation="sigmoid", seed=0)
    >>> net
    MLP([Dense(n_in=64, n_out=30, init='normal', l1=0.0, l2=0.0, dtype='float64'), Sigmoid(),
    Dense(n_in=30, n_out=10, init='normal', l1=0.0, l2=0.0, dtype='float64'), Identity()])
    """

    def __init__(
        self,
        sizes=None,
        *,
        layers=None,
        activation="sigmoid",
        output_activation="identity",
        init=None,
        dropout=0.0,
        l1=0.0,
        l2=0.0,
        seed=None,
        dtype=np.float64,
    ):
        if (sizes is None) == (layers is None):
            given = "neither" if sizes is None else "both"
            raise ArgumentTypeError(
                "sizes: expected the layer widths once, as MLP(sizes) or "
                f"MLP(layers=sizes), got {given}"
            )
        sizes = list(sizes if sizes is not None else layers)
        if len(sizes) < 2:
            fail("sizes", "at least two widths (input ... output)", sizes)
        sizes = [check_int(f"sizes[{i}]", s, low=1) for i, s in enumerate(sizes)]
        get_activation(activation), get_activation(output_activation, "output_activation")
        if init is None:
            init = "he" if str(activation).lower() == "relu" else "normal"
        rng = np.random.default_rng(seed)
        stack = []
        for i, (n_in, n_out) in enumerate(zip(sizes, sizes[1:], strict=False)):
            stack.append(Dense(n_in, n_out, init=init, l1=l1, l2=l2, rng=rng, dtype=dtype))
            if i < len(sizes) - 2:
                stack.append(get_activation(activation))
                if dropout:
                    stack.append(Dropout(dropout, rng=rng))
            else:
                stack.append(get_activation(output_activation, "output_activation"))
        super().__init__(stack)
