"""Exercise 02, backprop: the sigmoid, a dense layer forward and backward, SGD, a 2-layer net.

Student functions (``solutions/02_backprop.ipynb``), batch-first as in :mod:`tinyrl.nn`:

- ``sigmoid(Z)`` and ``sigmoid_prime(Z)``: ``sigma(z) = 1 / (1 + e^-z)`` and
  ``sigma'(z) = sigma(z) (1 - sigma(z))``;
- ``dense_forward(X, W, b)``: ``Z = X W + b``;
- ``dense_backward(X, W, delta)``: ``(dC/dX, dC/dW, dC/db) = (delta W^T, X^T delta,
  sum_batch delta)``;
- ``sgd_step(params, grads, lr)``: ``p <- p - lr g`` for every array, in place;
- ``backprop(X, Y, W1, b1, W2, b2)``: the gradients of the quadratic cost
  ``C = 1/(2n) sum ||sigma(sigma(X W1 + b1) W2 + b2) - Y||^2``; graded against tinyrl's
  backprop, which passes :func:`tinyrl.nn.gradcheck` on the same inputs (a test checks it).
"""

import numpy as np

from tinyrl.grading.spec import Check, Exercise, Mistake, allclose
from tinyrl.nn import Dense, Sequential, Sigmoid, losses, optim
from tinyrl.nn.activations import sigmoid as _sigma


def _z_inputs(rng):
    """Z of shape (3..6, 2..5), mostly |z| < 10, and one z above 709 and one below -709,
    where e^z overflows: a sigmoid written as e^z / (1 + e^z) gives NaN there."""
    shape = (int(rng.integers(3, 7)), int(rng.integers(2, 6)))
    Z = rng.normal(0.0, 3.0, size=shape)
    Z.flat[rng.choice(Z.size, size=2, replace=False)] = [
        rng.uniform(710, 1000),
        -rng.uniform(710, 1000),
    ]
    return (Z,)


def _sigmoid(Z):
    return Sigmoid().forward(Z)


def _sigmoid_prime(Z):
    layer = Sigmoid()
    layer.forward(Z)
    return layer.backward(np.ones_like(Z))  # sigma'(z) * 1


SIGMOID = Check(
    "sigmoid",
    "sigmoid",
    1,
    _z_inputs,
    _sigmoid,
    description="1 / (1 + exp(-z)), any shape",
    mistakes=(
        Mistake(
            "exp_plus_z",
            "exp(z) was used instead of exp(-z) (that is sigma(-z))",
            lambda Z: _sigma(-Z),
        ),
        Mistake("tanh", "tanh(z); the sigmoid is 1 / (1 + exp(-z)) = (1 + tanh(z/2)) / 2", np.tanh),
        Mistake(
            "overflow",
            "your sigmoid overflows for large z: e^z / (1 + e^z) is inf / inf "
            "= NaN once z > 709; 1 / (1 + e^-z) gives 1 there (and e^-z = inf for "
            "z < -709 gives 1 / inf = 0, as it should)",
            lambda Z: np.exp(Z) / (1.0 + np.exp(Z)),
        ),
    ),
)

SIGMOID_PRIME = Check(
    "sigmoid_prime",
    "sigmoid_prime",
    1,
    _z_inputs,
    _sigmoid_prime,
    description="sigma(z) (1 - sigma(z))",
    mistakes=(
        Mistake(
            "derivative_at_z",
            "the sigmoid's derivative was taken at z instead of at "
            "the activation: sigma'(z) = a (1 - a) with a = sigma(z), not z (1 - z)",
            lambda Z: Z * (1.0 - Z),
        ),
        Mistake("missing_one_minus", "only sigma(z): the factor (1 - sigma(z)) is missing", _sigma),
        Mistake(
            "one_plus",
            "sigma(z) (1 + sigma(z)); the factor is (1 - sigma(z))",
            lambda Z: _sigma(Z) * (1.0 + _sigma(Z)),
        ),
        Mistake(
            "one_minus_z",
            "sigma(z) (1 - z): the second factor is 1 - sigma(z), not 1 - z",
            lambda Z: _sigma(Z) * (1.0 - Z),
        ),
    ),
)


# -- a dense layer -------------------------------------------------------------------------
def _layer_inputs(rng):
    """X (batch, n_in), W (n_in, n_out), b (n_out,) with n_in != n_out (transposes fail)."""
    batch, n_in = int(rng.integers(3, 7)), int(rng.integers(2, 5))
    n_out = n_in + int(rng.integers(1, 3))
    return (rng.normal(size=(batch, n_in)), rng.normal(size=(n_in, n_out)), rng.normal(size=n_out))


def _dense(W, b):
    layer = Dense(*W.shape, seed=0)
    layer.W[...], layer.b[...] = W, b
    return layer


def _dense_forward(X, W, b):
    return _dense(W, b).forward(X)


FORWARD = Check(
    "dense_forward",
    "dense_forward",
    1,
    _layer_inputs,
    _dense_forward,
    description="Z = X W + b, shape (batch, n_out)",
    mistakes=(
        Mistake("no_bias", "the bias b was not added", lambda X, W, b: X @ W),
        Mistake(
            "activation_applied",
            "the sigmoid was applied: the dense layer returns "
            "z = x W + b; the activation is a layer of its own",
            lambda X, W, b: _sigma(X @ W + b),
        ),
    ),
)


def _backward_inputs(rng):
    X, W, b = _layer_inputs(rng)
    return X, W, rng.normal(size=(len(X), W.shape[1]))


def _dense_backward(X, W, delta):
    layer = _dense(W, np.zeros(W.shape[1]))
    layer.forward(X)
    grad_X = layer.backward(delta)
    return grad_X, layer.dW.copy(), layer.db.copy()


BACKWARD = Check(
    "dense_backward",
    "dense_backward",
    2,
    _backward_inputs,
    _dense_backward,
    description="(delta W^T, X^T delta, sum of delta over the batch)",
    mistakes=(
        Mistake(
            "mean_db",
            "dC/db was averaged over the batch; it is the sum of delta over "
            "the batch (the cost's 1/n is already in delta)",
            lambda X, W, d: (d @ W.T, X.T @ d, d.mean(axis=0)),
        ),
        Mistake(
            "mean_grads",
            "dC/dW and dC/db were divided by the batch size; the cost's 1/n is already in delta",
            lambda X, W, d: (d @ W.T, X.T @ d / len(X), d.mean(axis=0)),
        ),
        Mistake(
            "dW_transposed",
            "dC/dW has the shape of W transposed: dC/dW = X^T delta, of shape (n_in, n_out) like W",
            lambda X, W, d: (d @ W.T, d.T @ X, d.sum(0)),
        ),
        Mistake(
            "db_not_summed",
            "dC/db was not summed over the batch: it has shape (n_out,)",
            lambda X, W, d: (d @ W.T, X.T @ d, d),
        ),
    ),
)


# -- SGD -----------------------------------------------------------------------------------
def update_in_place(f, params, grads, lr):
    """Driver: the student's step must change the caller's arrays themselves (an optimiser
    gets a new dict of the network's arrays each time, ``net.parameters()``): grade the
    arrays ``params`` held before the call, whatever the dict holds after it."""
    arrays = dict(params)
    f(params, grads, lr)
    return arrays


def _sgd_inputs(rng):
    """Two weight matrices of the same shape and a bias; ``grads`` lists the names in
    another order than ``params`` (pairing them by position gives wrong updates)."""
    params = {
        "W1": rng.normal(size=(3, 2)),
        "b1": rng.normal(size=2),
        "W2": rng.normal(size=(3, 2)),
    }
    grads = {name: rng.normal(size=params[name].shape) for name in ("W2", "b1", "W1")}
    return params, grads, float(rng.choice([0.05, 0.1, 0.5]))


def _sgd(params, grads, lr):
    for name, p in params.items():
        p[...] = optim.sgd_update(p, grads[name], lr)  # p <- p - lr g, in the caller's array


def _ascent(params, grads, lr):
    for name in params:
        params[name] += lr * grads[name]


def _no_lr(params, grads, lr):
    for name in params:
        params[name] -= grads[name]


def _not_in_place(params, grads, lr):
    pass  # p = p - lr * g rebinds a name only


def _key_order(params, grads, lr):
    for p, g in zip(params.values(), grads.values()):
        p -= lr * g


SGD = Check(
    "sgd_step",
    "sgd_step",
    1,
    _sgd_inputs,
    _sgd,
    call=update_in_place,
    mutable=("params",),
    description="p <- p - lr g, in place, for every parameter array",
    template="arrays = dict(params)  # the arrays themselves must change\n"
    "sgd_step(params, grads, lr)\narrays",
    mistakes=(
        Mistake("ascent", "the gradient was added; descent subtracts lr * gradient", _ascent),
        Mistake("no_learning_rate", "the learning rate lr was left out", _no_lr),
        Mistake(
            "not_in_place",
            "the caller's arrays did not change: update each array in "
            "place, p -= lr * g (or params[name][...] = ...). p = p - lr * g only "
            "rebinds a local name, and params[name] = p - lr * g or a new dict returned "
            "put new arrays where the caller never looks: a network's parameters() "
            "gives a new dict of its arrays each time",
            _not_in_place,
        ),
        Mistake(
            "key_order",
            "parameters and gradients were paired by position (zip of "
            "the two dicts' values): pair them by name, grads[name], since two dicts "
            "need not list their names in the same order",
            _key_order,
        ),
    ),
)


# -- a two-layer sigmoid network -----------------------------------------------------------
def _net_inputs(rng):
    batch, n_in, n_hidden, n_out = 5, 3, 4, 2
    return (
        rng.normal(size=(batch, n_in)),
        rng.uniform(size=(batch, n_out)),
        rng.normal(size=(n_in, n_hidden)),
        rng.normal(size=n_hidden),
        rng.normal(size=(n_hidden, n_out)),
        rng.normal(size=n_out),
    )


def network(W1, b1, W2, b2) -> Sequential:
    """tinyrl's 2-layer sigmoid net with these weights (also used by the gradcheck test)."""
    return Sequential([_dense(W1, b1), Sigmoid(), _dense(W2, b2), Sigmoid()])


def _backprop(X, Y, W1, b1, W2, b2):
    net = network(W1, b1, W2, b2)
    net.backward(losses.quadratic.gradient(net.forward(X), Y))
    grads = net.gradients()
    return tuple(grads[name].copy() for name in ("dense0.W", "dense0.b", "dense1.W", "dense1.b"))


def _bp_mistake(
    *, prime_at_a=False, hidden_prime=True, output_prime=True, batch_mean=True, scale=1.0
):
    """The four backprop equations with one of them changed (``scale``: every gradient
    multiplied by it, or by ``1/n`` when it is ``"1/n"``)."""

    def backprop(X, Y, W1, b1, W2, b2):
        z1 = X @ W1 + b1
        a1 = _sigma(z1)
        z2 = a1 @ W2 + b2
        a2 = _sigma(z2)
        prime = (
            (lambda z, a: a * (1 - a))
            if not prime_at_a
            else (lambda z, a: _sigma(a) * (1 - _sigma(a)))
        )
        n = len(X) if batch_mean else 1
        delta2 = (a2 - Y) / n * (prime(z2, a2) if output_prime else 1)  # BP1
        delta1 = delta2 @ W2.T * (prime(z1, a1) if hidden_prime else 1)  # BP2
        grads = X.T @ delta1, delta1.sum(0), a1.T @ delta2, delta2.sum(0)  # BP3, BP4
        factor = 1.0 / len(X) if scale == "1/n" else scale
        return tuple(g * factor for g in grads)

    return backprop


BACKPROP = Check(
    "backprop",
    "backprop",
    2,
    _net_inputs,
    _backprop,
    compare=allclose(rtol=1e-5, atol=1e-9),
    description="gradients of a 2-layer sigmoid net (they pass the gradient check)",
    mistakes=(
        Mistake(
            "prime_at_activation",
            "sigma' was evaluated at the activation a instead of "
            "at z: sigma'(z) = a (1 - a), not sigma'(a)",
            _bp_mistake(prime_at_a=True),
        ),
        Mistake(
            "no_hidden_prime",
            "the hidden delta lacks the factor sigma'(z1): delta1 = (delta2 W2^T) * sigma'(z1)",
            _bp_mistake(hidden_prime=False),
        ),
        Mistake(
            "no_output_prime",
            "the output delta lacks the factor sigma'(z2): "
            "delta2 = (a2 - Y) / n * sigma'(z2), the cost's gradient times the output "
            "sigmoid's derivative",
            _bp_mistake(output_prime=False),
        ),
        Mistake(
            "summed_cost",
            "the gradients are n times too large: the quadratic cost "
            "averages over the batch, C = 1/(2n) sum ||a - y||^2",
            _bp_mistake(batch_mean=False),
        ),
        Mistake(
            "mean_twice",
            "the gradients are n times too small: the 1/n of the mean "
            "was applied twice (it is in delta2 already, and dense_backward sums over "
            "the batch)",
            _bp_mistake(scale="1/n"),
        ),
        Mistake(
            "sign_flipped",
            "every gradient has the wrong sign: the output error is "
            "a2 - Y (the derivative of 1/2 (a - y)^2), not Y - a2",
            _bp_mistake(scale=-1.0),
        ),
    ),
)

EXERCISE = Exercise(
    id="02",
    title="Backprop",
    references=("tinyrl.nn",),
    checks=(SIGMOID, SIGMOID_PRIME, FORWARD, BACKWARD, SGD, BACKPROP),
    timeout=5.0,
)
