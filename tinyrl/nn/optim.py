"""Gradient descent and its variants: the lecture's update rules, then the optimisers.

For parameters ``theta`` with gradient ``g = dC/dtheta`` and learning rate ``lr``:

    SGD       theta <- theta - lr g
    momentum  v <- mu v - lr g;  theta <- theta + v
    Nesterov  v <- mu v - lr g;  theta <- theta + mu v - lr g
    RMSprop   s <- rho s + (1 - rho) g^2;  theta <- theta - lr g / (sqrt(s) + eps)
    Adam      m <- b1 m + (1 - b1) g;  v <- b2 v + (1 - b2) g^2;
              theta <- theta - lr m_hat / (sqrt(v_hat) + eps),
              m_hat = m / (1 - b1^t),  v_hat = v / (1 - b2^t)

The functions below are these rules, one each, on arrays of any shape (new arrays out).
The classes ``SGD``, ``RMSprop`` and ``Adam`` apply them to a whole network, **in place**
and without temporaries (:mod:`tinyrl.nn._inplace`, equal to these to the last bit).
"""

from __future__ import annotations

import numpy as np

from tinyrl._checks import check_number, fail
from tinyrl.nn import _inplace


def sgd_update(theta, g, lr):
    """The lecture's gradient-descent step ``theta <- theta - lr g``.

    Parameters
    ----------
    theta, g : ndarray, both of the parameter's shape
    lr : float

    Returns
    -------
    theta : ndarray of the same shape, a new array
    """
    return theta - lr * g


def momentum_update(theta, g, v, lr, mu):
    """Momentum (Polyak's heavy ball): ``v <- mu v - lr g;  theta <- theta + v``.

    Parameters
    ----------
    theta, g, v : ndarray, all of the parameter's shape
        ``v`` is the velocity, 0 before the first step.
    lr, mu : float

    Returns
    -------
    theta, v : ndarrays of the same shape, new arrays
    """
    v = mu * v - lr * g
    return theta + v, v


def nesterov_update(theta, g, v, lr, mu):
    """Nesterov momentum (Sutskever et al., 2013, as PyTorch writes it):
    ``v <- mu v - lr g;  theta <- theta + (mu v - lr g)``: the step looks ahead along ``v``.

    Parameters and returns as :func:`momentum_update`.
    """
    v = mu * v - lr * g
    return theta + (mu * v - lr * g), v


def rmsprop_update(theta, g, s, lr, rho, eps):
    """RMSprop (Hinton's lecture 6e; Karpathy's Pong uses it):
    ``s <- rho s + (1 - rho) g^2;  theta <- theta - lr g / (sqrt(s) + eps)``.

    Parameters
    ----------
    theta, g, s : ndarray, all of the parameter's shape
        ``s`` is the running mean of ``g^2``, 0 before the first step.
    lr, rho, eps : float

    Returns
    -------
    theta, s : ndarrays of the same shape, new arrays
    """
    s = rho * s + (1 - rho) * g**2
    return theta - lr * g / (np.sqrt(s) + eps), s


def adam_update(theta, g, m, v, t, lr, beta1, beta2, eps):
    """Adam (Kingma and Ba, 2015, Algorithm 1), step ``t = 1, 2, ...``:
    ``m <- b1 m + (1 - b1) g;  v <- b2 v + (1 - b2) g^2;``
    ``theta <- theta - lr m_hat / (sqrt(v_hat) + eps)`` with the bias corrections
    ``m_hat = m / (1 - b1^t)``, ``v_hat = v / (1 - b2^t)`` (both moments start at 0).

    Parameters
    ----------
    theta, g, m, v : ndarray, all of the parameter's shape
    t : int
        The step number, from 1.
    lr, beta1, beta2, eps : float

    Returns
    -------
    theta, m, v : ndarrays of the same shape, new arrays

    Examples
    --------
    Bias correction makes the first step ``-lr sign(g)``, whatever the size of ``g``:

    >>> theta, m, v = adam_update(np.zeros(2), np.array([20.0, -0.5]), np.zeros(2),
    ...                           np.zeros(2), t=1, lr=0.1, beta1=0.9, beta2=0.999, eps=1e-8)
    >>> theta
    array([-0.1,  0.1])
    """
    m = beta1 * m + (1 - beta1) * g
    v = beta2 * v + (1 - beta2) * g**2
    v_hat = v / (1 - beta2**t)
    # lr m_hat with m_hat = m / (1 - b1^t), the scalars multiplied first as in _inplace
    # (so that the two agree to the last bit)
    lr_m_hat = lr * (1 / (1 - beta1**t)) * m
    return theta - lr_m_hat / (np.sqrt(v_hat) + eps), m, v


# -- the optimisers: one per rule, with the state of every parameter of a network -----------
class Optimizer:
    """Base class: ``step`` updates every parameter array in place with ``_update``.

    ``optimizer.step(params, grads)`` takes two dicts name -> ndarray (``net.parameters()``
    and ``net.gradients()``) and changes each array of ``params`` in place. State
    (velocities, running averages) is kept per name in ``state``, so one optimiser serves
    one network; ``t`` counts the steps.

    >>> w = {"w": np.array([1.0])}
    >>> SGD(lr=0.1).step(w, {"w": np.array([2.0])})
    >>> w["w"]
    array([0.8])
    """

    def __init__(self, lr):
        self.lr = check_number("lr", lr, low=0, low_open=True)
        self.state = {}  # per-parameter arrays, by name
        self.t = 0  # number of steps taken
        self._scratch = {}  # per-parameter _inplace.Scratch, by name (no state)

    def step(self, params: dict, grads: dict) -> None:
        """One update of every array in ``params`` (in place) from ``grads``."""
        self.t += 1
        for name, p in params.items():
            self._update(name, p, grads[name])

    def _state(self, name, key, like):
        """A zero-initialised state array for parameter ``name``, created on first use."""
        slot = self.state.setdefault(name, {})
        if key not in slot:
            slot[key] = np.zeros_like(like)
        return slot[key]

    def _work(self, name, like) -> _inplace.Scratch:
        """The work arrays of parameter ``name``, created on its first step."""
        if name not in self._scratch:
            self._scratch[name] = _inplace.Scratch.like(like)
        return self._scratch[name]

    def __repr__(self):
        hidden = ("state", "t", "_scratch")
        args = ", ".join(f"{k}={v!r}" for k, v in vars(self).items() if k not in hidden)
        return f"{type(self).__name__}({args})"


class SGD(Optimizer):
    """Stochastic gradient descent (:func:`sgd_update`), optionally with momentum ``mu``
    (:func:`momentum_update`) or Nesterov momentum (:func:`nesterov_update`)."""

    def __init__(self, lr=0.1, *, momentum=0.0, nesterov=False):
        super().__init__(lr)
        self.momentum = check_number("momentum", momentum, low=0, high=1, high_open=True)
        if nesterov and not momentum:
            fail("momentum", "a number in (0, 1) when nesterov=True", momentum)
        self.nesterov = bool(nesterov)

    def _update(self, name, p, g):
        work = self._work(name, p)
        if not self.momentum:
            _inplace.sgd_update(p, g, self.lr, work)
            return
        rule = _inplace.nesterov_update if self.nesterov else _inplace.momentum_update
        rule(p, g, self._state(name, "velocity", p), self.lr, self.momentum, self.t, work)


class RMSprop(Optimizer):
    """RMSprop (:func:`rmsprop_update`) with decay ``rho`` of the mean of ``g^2``."""

    def __init__(self, lr=1e-3, *, rho=0.99, eps=1e-8):
        super().__init__(lr)
        self.rho = check_number("rho", rho, low=0, high=1, high_open=True)
        self.eps = check_number("eps", eps, low=0, low_open=True)

    def _update(self, name, p, g):
        _inplace.rmsprop_update(
            p,
            g,
            self._state(name, "square_avg", p),
            self.lr,
            self.rho,
            self.eps,
            self.t,
            self._work(name, p),
        )


class Adam(Optimizer):
    """Adam (:func:`adam_update`), with bias correction; PyTorch's defaults."""

    def __init__(self, lr=1e-3, *, beta1=0.9, beta2=0.999, eps=1e-8):
        super().__init__(lr)
        self.beta1 = check_number("beta1", beta1, low=0, high=1, high_open=True)
        self.beta2 = check_number("beta2", beta2, low=0, high=1, high_open=True)
        self.eps = check_number("eps", eps, low=0, low_open=True)

    def _update(self, name, p, g):
        m, v = self._state(name, "m", p), self._state(name, "v", p)
        _inplace.adam_update(
            p, g, m, v, self.t, self.lr, self.beta1, self.beta2, self.eps, self._work(name, p)
        )


def clip_grad_norm(grads: dict, max_norm: float) -> float:
    """Scale all gradients in place so that their global L2 norm is at most ``max_norm``.

    Parameters
    ----------
    grads : dict of name -> ndarray
    max_norm : float

    Returns
    -------
    float
        The global norm ``sqrt(sum_i ||g_i||^2)`` before clipping.
    """
    max_norm = check_number("max_norm", max_norm, low=0, low_open=True)
    norm = float(np.sqrt(sum(float(np.vdot(g, g)) for g in grads.values())))
    if norm > max_norm:
        scale = max_norm / (norm + 1e-12)
        for g in grads.values():
            g *= scale
    return norm
