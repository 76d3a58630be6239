"""Inverted dropout (Srivastava et al., 2014), the lecture's cure for overfitting.

In training mode each unit is zeroed with probability ``p`` and the survivors are scaled by
``1 / (1 - p)`` ("inverted": scale at train time so that evaluation needs no change). The
same mask is used by ``backward``: a unit dropped in the forward pass gets no gradient. In
eval mode (``layer.training = False``, or ``net.eval()``) the layer is the identity.
"""

from __future__ import annotations

import numpy as np

from tinyrl._checks import check_number
from tinyrl.nn.layers import Layer


class Dropout(Layer):
    """Inverted dropout with drop probability ``p``.

    Parameters
    ----------
    p : float in [0, 1)
        Probability of dropping each unit (the lecture's 0.5 is the usual choice for
        hidden layers; never put dropout on the output layer).
    seed : int or None
        Seed of the layer's mask generator; ignored when ``rng`` is given.
    rng : numpy.random.Generator, optional

    Examples
    --------
    >>> drop = Dropout(0.5, seed=0)
    >>> out = drop.forward(np.ones((2, 4)))
    >>> sorted(set(out.ravel().tolist()))   # dropped units are 0, survivors scaled by 1/(1-p)
    [0.0, 2.0]
    >>> drop.training = False
    >>> drop.forward(np.ones((1, 3)))
    array([[1., 1., 1.]])
    """

    def __init__(self, p=0.5, *, seed=None, rng=None):
        self.p = check_number("p", p, low=0, high=1, high_open=True)  # the drop probability
        self.rng = np.random.default_rng(seed) if rng is None else rng
        self.fixed_mask = None
        self._mask = None

    def fix_mask(self, mask) -> None:
        """Use ``mask`` (0/1 of shape ``(batch, n)``) for every forward, e.g. in a gradient
        check; ``fix_mask(None)`` returns to drawing a fresh mask per forward call."""
        self.fixed_mask = None if mask is None else np.asarray(mask, dtype=bool)

    def forward(self, X):
        """``X * mask / (1 - p)`` in training mode, ``X`` in eval mode.

        Parameters
        ----------
        X : ndarray of shape (batch, n)

        Returns
        -------
        ndarray of shape (batch, n)
        """
        if not self.training or self.p == 0.0:
            self._mask = None
            return X
        if self.fixed_mask is not None:
            if self.fixed_mask.shape != X.shape:
                raise ValueError(
                    f"{self.name} input: expected shape {self.fixed_mask.shape} "
                    f"like the fixed mask, got shape {X.shape}"
                )
            keep = self.fixed_mask
        else:
            keep = self.rng.random(X.shape) >= self.p  # (batch, n), True = kept
        # Scaled mask, kept for backward: the same units are dropped in both passes.
        self._mask = keep * np.asarray(1.0 / (1.0 - self.p), dtype=X.dtype)
        return X * self._mask

    def backward(self, grad_out):
        """``grad_out * mask / (1 - p)`` with the mask of the last forward."""
        return grad_out if self._mask is None else grad_out * self._mask

    def config(self) -> dict:
        return {"p": self.p}
