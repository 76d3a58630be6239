"""What :class:`~tinyrl.agents.ppo.PPO` is built from, apart from its mathematics.

- :func:`check_spaces`: the observation and action spaces PPO can learn on;
- :func:`make_network`: an MLP with orthogonal initial weights (the initialisation PPO's
  reference implementations use: gain sqrt(2) for hidden layers, a small one for the
  policy's output so that the first policy is close to uniform / centred);
- :func:`flat_parameters`: every weight of both networks (and log sigma) as views into one
  vector, and every gradient into another, so that one Adam step and one norm serve all of
  them (Adam is elementwise, so this is the same update as one Adam step per array; a
  minibatch step of PPO on Pendulum took 30% less time);
- :class:`RunningMeanStd`: running mean and variance of a stream of batches (Chan et al.'s
  parallel update), for observation and reward normalisation.
"""

from __future__ import annotations

import math

import numpy as np

from tinyrl._checks import check_int, fail
from tinyrl.nn import MLP, Sequential

__all__ = ["check_spaces", "make_network", "flat_parameters", "RunningMeanStd", "ActionSpec"]


class ActionSpec:
    """The action space as PPO sees it.

    Attributes
    ----------
    discrete : bool
    size : int
        act_dim for a Box (the Gaussian's dimension), n for a Discrete (the logits).
    start : int
        First action of a Discrete space (0 for Box).
    low, high : ndarray of shape (act_dim,) or None
        The Box's bounds; sampled actions are clipped to them.
    dtype : numpy dtype of the actions returned
    """

    def __init__(self, discrete, size, start=0, low=None, high=None, dtype=np.float64):
        self.discrete, self.size, self.start = discrete, size, start
        self.low, self.high, self.dtype = low, high, np.dtype(dtype)


def check_spaces(observation_space, action_space) -> tuple[tuple, ActionSpec]:
    """(obs_shape, ActionSpec) of a Box observation space and a Box or Discrete action space.

    Anything else is a ``TypeError`` saying what PPO needs.
    """
    shape = getattr(observation_space, "shape", None)
    if shape is None or len(shape) != 1 or not hasattr(observation_space, "low"):
        raise TypeError(
            f"PPO needs a Box observation space of shape (n_features,), got {observation_space!r}"
        )
    if getattr(action_space, "n", None) is not None and getattr(action_space, "shape", ()) == ():
        n = check_int("action_space.n", action_space.n, low=2)  # one action: nothing to learn
        start = check_int("action_space.start", getattr(action_space, "start", 0))
        return tuple(shape), ActionSpec(True, n, start, dtype=np.int64)
    a_shape = getattr(action_space, "shape", None)
    if a_shape is None or len(a_shape) != 1 or not hasattr(action_space, "low"):
        raise TypeError(
            f"PPO needs a Box action space of shape (act_dim,) (a Gaussian policy) or a "
            f"Discrete one (a categorical policy), got {action_space!r}"
        )
    low = np.asarray(action_space.low, dtype=np.float64)
    high = np.asarray(action_space.high, dtype=np.float64)
    dtype = getattr(action_space, "dtype", None) or np.float32
    return tuple(shape), ActionSpec(False, a_shape[0], 0, low, high, dtype)


def make_network(sizes, activation, output_gain, rng, dtype) -> MLP:
    """MLP of widths ``sizes`` with orthogonal weights (hidden gain sqrt(2)) and zero biases."""
    net = MLP(sizes, activation=activation, seed=int(rng.integers(2**31)), dtype=dtype)
    dense = [layer for layer in net.layers if hasattr(layer, "W")]
    for i, layer in enumerate(dense):
        gain = output_gain if i == len(dense) - 1 else math.sqrt(2.0)
        a = rng.standard_normal((max(layer.W.shape), min(layer.W.shape)))
        q, r = np.linalg.qr(a)  # q: orthonormal columns
        q *= np.sign(np.diag(r))  # a uniform draw from the orthogonal matrices
        layer.W[...] = gain * (q if layer.W.shape[0] >= layer.W.shape[1] else q.T)
        layer.b[...] = 0.0
    return net


def flat_parameters(networks, extra: np.ndarray):
    """Rebind the Dense weights of ``networks`` and the array ``extra`` to views into one vector.

    Returns (theta, grad, extra_view, extra_grad_view): ``theta`` of shape (n_params,)
    holds every weight, bias and ``extra`` (copied in), ``grad`` the matching gradients,
    which each layer's ``backward`` now writes in place. The networks are rebuilt around
    their (same) layers, so that their ``parameters()`` are the views.
    """
    dense = [layer for net in networks for layer in net.layers if hasattr(layer, "W")]
    sizes = [a.size for layer in dense for a in (layer.W, layer.b)] + [extra.size]
    dtype = dense[0].W.dtype
    theta, grad = np.zeros(sum(sizes), dtype), np.zeros(sum(sizes), dtype)
    offset = 0

    def views(array):
        nonlocal offset
        p = theta[offset : offset + array.size].reshape(array.shape)
        g = grad[offset : offset + array.size].reshape(array.shape)
        p[...] = array
        offset += array.size
        return p, g

    for layer in dense:
        layer.W, layer.dW = views(layer.W)
        layer.b, layer.db = views(layer.b)
    extra_view, extra_grad = views(extra)
    for net in networks:
        Sequential.__init__(net, net.layers)
    return theta, grad, extra_view, extra_grad


class RunningMeanStd:
    """The mean and variance of every batch seen so far, updated batch by batch.

    Parameters
    ----------
    shape : tuple
        Shape of one sample, e.g. (n_features,) or () for scalars.

    >>> rms = RunningMeanStd((2,))
    >>> rms.update(np.array([[0.0, 1.0], [2.0, 3.0]])); rms.update(np.array([[4.0, 5.0]]))
    >>> rms.mean.tolist(), rms.var.tolist()
    ([2.0, 3.0], [2.6666666666666665, 2.6666666666666665])
    """

    def __init__(self, shape=()):
        self.mean = np.zeros(shape)
        self.var = np.ones(shape)
        self.count = 0

    def update(self, x) -> None:
        """Merge a batch ``x`` of shape (batch, *shape) into the statistics."""
        n = len(x)
        if n == 0:
            return
        mean, var = x.mean(axis=0), x.var(axis=0)
        if self.count == 0:
            self.mean, self.var, self.count = mean, var, n
            return
        total = self.count + n
        delta = mean - self.mean
        m2 = self.var * self.count + var * n + delta**2 * self.count * n / total
        self.mean = self.mean + delta * n / total
        self.var, self.count = m2 / total, total

    def normalize(self, x, clip=10.0):
        """(x - mean) / sqrt(var + 1e-8), clipped to [-clip, clip]; the shape of ``x``."""
        z = (x - self.mean) / np.sqrt(self.var + 1e-8)
        return np.minimum(np.maximum(z, -clip, out=z), clip, out=z)  # np.clip, without its overhead

    def state(self) -> dict:
        return {"mean": self.mean, "var": self.var, "count": np.array(self.count)}

    def load_state(self, state: dict) -> None:
        self.mean = np.array(state["mean"], dtype=np.float64)
        self.var = np.array(state["var"], dtype=np.float64)
        self.count = int(state["count"])
        if self.count < 0 or np.any(self.var < 0):
            fail("state", "a count >= 0 and variances >= 0", state)
