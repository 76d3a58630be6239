"""Gradient-descent optimisers and gradient clipping.

``optimizer.step(params, grads)`` updates every array of ``params`` **in place** from the
array of the same name in ``grads`` (both dicts name -> ndarray, as returned by
``net.parameters()`` and ``net.gradients()``). State (velocities, running averages) is
kept per name, so one optimiser serves one network.

The update rules allocate nothing after the first step: every intermediate goes into a
preallocated scratch array of the parameter's shape and dtype (``out=``, ``*=``, ``+=``),
because a fresh temporary per operation is what made a step slow (a 256x256 float32
array is 256 KB, and a new one costs an allocation and page faults). The operations and
their order are those of the plain formulas, so the results are the same to the last bit.

>>> w = {"w": np.array([1.0])}
>>> SGD(lr=0.1).step(w, {"w": np.array([2.0])})
>>> w["w"]
array([0.8])
"""
from __future__ import annotations

import numpy as np


def _positive(name, value):
    if not value > 0:
        raise ValueError(f"{name} must be > 0; got {value!r}")
    return float(value)


def _fraction(name, value):
    if not 0.0 <= value < 1.0:
        raise ValueError(f"{name} must be in [0, 1); got {value!r}")
    return float(value)


FLUSH_EVERY = 16    # steps between two flushes of subnormal state (see _flush_subnormals)


class Optimizer:
    """Base class: ``step`` loops over the parameter arrays and calls ``_update``."""

    def __init__(self, lr):
        self.lr = _positive("lr", lr)
        self.state = {}                 # per-parameter arrays, by name
        self.t = 0                      # number of steps taken
        self._scratch = {}              # per-parameter work arrays, by name (no state)

    def step(self, params: dict, grads: dict) -> None:
        """One update of every array in ``params`` (in place) from ``grads``."""
        self.t += 1
        for name, p in params.items():
            self._update(name, p, grads[name])

    def _buffer(self, name, key, like):
        """A zero-initialised state array for parameter ``name``, created on first use."""
        slot = self.state.setdefault(name, {})
        if key not in slot:
            slot[key] = np.zeros_like(like)
        return slot[key]

    def _work(self, name, like):
        """Two uninitialised arrays shaped like ``like`` for parameter ``name``'s intermediates.

        Created on the first step and reused afterwards. Two, not one: ``lr g / (sqrt(s) +
        eps)`` (and Nesterov's ``mu v - lr g``) needs numerator and denominator at once, and
        computing them in the formula's order is what keeps the results bit-for-bit.
        """
        if name not in self._scratch:
            self._scratch[name] = (np.empty_like(like), np.empty_like(like),
                                   np.empty(like.shape, dtype=bool))
        return self._scratch[name][:2]

    def _flush_subnormals(self, name, a, decay):
        """Every ``FLUSH_EVERY`` steps, zero the entries of state ``a`` that would otherwise
        sink below the smallest normal float before the next flush, in place.

        A state that decays without gradient (a dead ReLU unit's ``m <- b1 m``) sinks into
        the subnormal range, where every multiply costs ~100x: in the DQN benchmark most of
        Adam's first moment was subnormal and a step took 4x longer. Such an entry moves
        the weight by less than its rounding error, so flushing it leaves the results alone.
        Between two flushes an entry shrinks at most by ``decay ** FLUSH_EVERY``, so zeroing
        ``|a| < smallest_normal / decay ** FLUSH_EVERY`` keeps every state normal at every
        step, while the three passes over ``a`` run once in ``FLUSH_EVERY`` steps.
        """
        horizon = decay ** FLUSH_EVERY
        if self.t % FLUSH_EVERY or horizon == 0.0:  # decay 0: nothing carries over
            return
        tmp, _, small = self._scratch[name]
        np.abs(a, out=tmp)
        np.less(tmp, np.finfo(a.dtype).smallest_normal / horizon, out=small)
        np.copyto(a, 0, where=small)

    def __repr__(self):
        hidden = ("state", "t", "_scratch")
        args = ", ".join(f"{k}={v!r}" for k, v in vars(self).items() if k not in hidden)
        return f"{type(self).__name__}({args})"


class SGD(Optimizer):
    """Stochastic gradient descent, optionally with (Nesterov) momentum.

    Plain: ``w <- w - lr * dC/dw`` (the lecture's rule). Momentum ``mu``:
    ``v <- mu v - lr g;  w <- w + v``. Nesterov (Sutskever et al., 2013, in the form
    PyTorch uses): ``v <- mu v - lr g;  w <- w + mu v - lr g``.
    """

    def __init__(self, lr=0.1, *, momentum=0.0, nesterov=False):
        super().__init__(lr)
        self.momentum = _fraction("momentum", momentum)
        if nesterov and not momentum:
            raise ValueError("nesterov=True needs momentum > 0; got momentum=0")
        self.nesterov = bool(nesterov)

    def _update(self, name, p, g):
        tmp, step = self._work(name, p)
        np.multiply(self.lr, g, out=step)               # step = lr g
        if not self.momentum:
            p -= step                                   # w <- w - lr g
            return
        v = self._buffer(name, "velocity", p)
        v *= self.momentum
        v -= step                                       # v <- mu v - lr g
        self._flush_subnormals(name, v, self.momentum)
        if self.nesterov:
            np.multiply(self.momentum, v, out=tmp)
            tmp -= step                                 # tmp = mu v - lr g
            p += tmp                                    # w <- w + mu v - lr g
        else:
            p += v                                      # w <- w + v


class RMSprop(Optimizer):
    """RMSprop (Hinton's lecture 6e; Karpathy's Pong uses it):
    ``s <- rho s + (1 - rho) g^2;  w <- w - lr g / (sqrt(s) + eps)``.
    """

    def __init__(self, lr=1e-3, *, rho=0.99, eps=1e-8):
        super().__init__(lr)
        self.rho = _fraction("rho", rho)
        self.eps = _positive("eps", eps)

    def _update(self, name, p, g):
        s = self._buffer(name, "square_avg", p)
        tmp, step = self._work(name, p)
        s *= self.rho
        np.square(g, out=tmp)
        tmp *= 1.0 - self.rho
        s += tmp                                        # s <- rho s + (1 - rho) g^2
        self._flush_subnormals(name, s, self.rho)
        np.multiply(self.lr, g, out=step)
        np.sqrt(s, out=tmp)
        tmp += self.eps
        step /= tmp                                     # step = lr g / (sqrt(s) + eps)
        p -= step                                       # w <- w - step


class Adam(Optimizer):
    """Adam (Kingma and Ba, 2015), with bias correction:
    ``m <- b1 m + (1 - b1) g;  v <- b2 v + (1 - b2) g^2;``
    ``w <- w - lr m_hat / (sqrt(v_hat) + eps)`` where ``m_hat = m / (1 - b1^t)``,
    ``v_hat = v / (1 - b2^t)``.
    """

    def __init__(self, lr=1e-3, *, beta1=0.9, beta2=0.999, eps=1e-8):
        super().__init__(lr)
        self.beta1 = _fraction("beta1", beta1)
        self.beta2 = _fraction("beta2", beta2)
        self.eps = _positive("eps", eps)

    def _update(self, name, p, g):
        m = self._buffer(name, "m", p)
        v = self._buffer(name, "v", p)
        tmp, step = self._work(name, p)
        m *= self.beta1
        np.multiply(1.0 - self.beta1, g, out=tmp)
        m += tmp                                        # m <- b1 m + (1 - b1) g
        self._flush_subnormals(name, m, self.beta1)
        v *= self.beta2
        np.square(g, out=tmp)
        tmp *= 1.0 - self.beta2
        v += tmp                                        # v <- b2 v + (1 - b2) g^2
        self._flush_subnormals(name, v, self.beta2)
        m_hat_scale = 1.0 / (1.0 - self.beta1 ** self.t)
        np.multiply(self.lr * m_hat_scale, m, out=step)    # lr m_hat, m_hat = m / (1 - b1^t)
        np.divide(v, 1.0 - self.beta2 ** self.t, out=tmp)  # v_hat = v / (1 - b2^t)
        np.sqrt(tmp, out=tmp)
        tmp += self.eps
        step /= tmp                                     # step = lr m_hat / (sqrt(v_hat) + eps)
        p -= step                                       # w <- w - step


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
    max_norm = _positive("max_norm", max_norm)
    norm = float(np.sqrt(sum(float(np.vdot(g, g)) for g in grads.values())))
    if norm > max_norm:
        scale = max_norm / (norm + 1e-12)
        for g in grads.values():
            g *= scale
    return norm
