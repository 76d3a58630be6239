"""The optimisers' update rules done in place: no temporary arrays after the first step.

Each function here is the plain rule of the same name in :mod:`tinyrl.nn.optim`, with the
same operations in the same order, writing into the caller's arrays instead of returning
new ones; so the results are equal to the last bit (``tests/nn/test_optim_in_place.py``
holds every rule to its plain version over many steps). Every intermediate goes into a
preallocated :class:`Scratch` of the parameter's shape and dtype (``out=``, ``*=``, ``+=``),
because a fresh temporary per operation is what made a step slow: a 256x256 float32 array
is 256 KB, and a new one costs an allocation and page faults.

One thing the plain rules need not do: :func:`flush_subnormals` zeroes state that decays
towards the subnormal floats, where arithmetic is ~100x slower.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

FLUSH_EVERY = 16  # steps between two flushes of subnormal state (see flush_subnormals)


@dataclass
class Scratch:
    """Work arrays for one parameter's update, made on its first step and reused.

    Two arrays of values, not one: ``lr g / (sqrt(s) + eps)`` (and Nesterov's
    ``mu v - lr g``) needs numerator and denominator at once, and computing them in the
    formula's order is what keeps the results bit for bit.
    """

    tmp: np.ndarray  # an intermediate (g^2, sqrt(s) + eps, |state|), like the parameter
    step: np.ndarray  # the step being built (lr g, then lr g / ...), like the parameter
    small: np.ndarray  # bool, like the parameter: the state entries flush_subnormals zeroes

    @classmethod
    def like(cls, theta: np.ndarray) -> Scratch:
        """Uninitialised work arrays of ``theta``'s shape (and dtype, for the values)."""
        return cls(np.empty_like(theta), np.empty_like(theta), np.empty(theta.shape, bool))


def flush_subnormals(state: np.ndarray, decay: float, t: int, work: Scratch) -> None:
    """Every ``FLUSH_EVERY`` steps, zero the entries of ``state`` (in place) that would
    otherwise sink below the smallest normal float before the next flush.

    A state that decays without gradient (a dead ReLU unit's ``m <- b1 m``) sinks into the
    subnormal range, where every multiply costs ~100x: in the DQN benchmark most of Adam's
    first moment was subnormal and a step took 4x longer. Such an entry moves the weight by
    less than its rounding error, so flushing it leaves the results alone. Between two
    flushes an entry shrinks at most by ``decay ** FLUSH_EVERY``, so zeroing
    ``|state| < smallest_normal / decay ** FLUSH_EVERY`` keeps every state normal at every
    step, while the three passes over ``state`` run once in ``FLUSH_EVERY`` steps.
    """
    horizon = decay**FLUSH_EVERY
    if t % FLUSH_EVERY or horizon == 0.0:  # decay 0: nothing carries over
        return
    np.abs(state, out=work.tmp)
    np.less(work.tmp, np.finfo(state.dtype).smallest_normal / horizon, out=work.small)
    np.copyto(state, 0, where=work.small)


def sgd_update(theta, g, lr, work: Scratch) -> None:
    """``theta <- theta - lr g`` in place."""
    np.multiply(lr, g, out=work.step)  # step = lr g
    theta -= work.step


def _velocity(g, v, lr, mu, t, work: Scratch) -> None:
    """``v <- mu v - lr g`` in place, leaving ``lr g`` in ``work.step``."""
    np.multiply(lr, g, out=work.step)  # step = lr g
    v *= mu
    v -= work.step  # v <- mu v - lr g
    flush_subnormals(v, mu, t, work)


def momentum_update(theta, g, v, lr, mu, t, work: Scratch) -> None:
    """``v <- mu v - lr g;  theta <- theta + v``, both in place (``t``: the step number)."""
    _velocity(g, v, lr, mu, t, work)
    theta += v


def nesterov_update(theta, g, v, lr, mu, t, work: Scratch) -> None:
    """``v <- mu v - lr g;  theta <- theta + (mu v - lr g)``, both in place."""
    _velocity(g, v, lr, mu, t, work)
    np.multiply(mu, v, out=work.tmp)
    work.tmp -= work.step  # tmp = mu v - lr g
    theta += work.tmp


def rmsprop_update(theta, g, s, lr, rho, eps, t, work: Scratch) -> None:
    """``s <- rho s + (1 - rho) g^2;  theta <- theta - lr g / (sqrt(s) + eps)``, in place."""
    tmp, step = work.tmp, work.step
    s *= rho
    np.square(g, out=tmp)
    tmp *= 1.0 - rho
    s += tmp  # s <- rho s + (1 - rho) g^2
    flush_subnormals(s, rho, t, work)
    np.multiply(lr, g, out=step)
    np.sqrt(s, out=tmp)
    tmp += eps
    step /= tmp  # step = lr g / (sqrt(s) + eps)
    theta -= step


def adam_update(theta, g, m, v, t, lr, beta1, beta2, eps, work: Scratch) -> None:
    """Adam's step ``t`` (from 1) in place: ``m``, ``v`` and then ``theta``."""
    tmp, step = work.tmp, work.step
    m *= beta1
    np.multiply(1.0 - beta1, g, out=tmp)
    m += tmp  # m <- b1 m + (1 - b1) g
    flush_subnormals(m, beta1, t, work)
    v *= beta2
    np.square(g, out=tmp)
    tmp *= 1.0 - beta2
    v += tmp  # v <- b2 v + (1 - b2) g^2
    flush_subnormals(v, beta2, t, work)
    m_hat_scale = 1.0 / (1.0 - beta1**t)
    np.multiply(lr * m_hat_scale, m, out=step)  # lr m_hat, m_hat = m / (1 - b1^t)
    np.divide(v, 1.0 - beta2**t, out=tmp)  # v_hat = v / (1 - b2^t)
    np.sqrt(tmp, out=tmp)
    tmp += eps
    step /= tmp  # step = lr m_hat / (sqrt(v_hat) + eps)
    theta -= step
