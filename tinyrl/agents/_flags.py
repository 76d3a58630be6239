"""A bool check for the agents: ``terminated``, ``truncated`` and DQNConfig's ``double``.

``bool(x)`` makes ``"False"`` true, so a flag must be a real bool: ``bool``, ``numpy.bool_``
or a 0-d NumPy bool array (what Gymnasium's and tinyrl's environments return). Strings,
None, numbers (also 0 and 1) are refused in the format of :mod:`tinyrl._checks`.
"""

from __future__ import annotations

import numpy as np

from tinyrl._checks import ArgumentTypeError, fail

__all__ = ["check_bool"]


def check_bool(name: str, value) -> bool:
    """``value`` as a Python bool if it is a bool, ``numpy.bool_`` or 0-d bool array.

    Cheap for a Python bool (agents call it at every step).
    """
    if value is True or value is False:
        return value
    if isinstance(value, np.bool_) or (
        isinstance(value, np.ndarray) and value.shape == () and value.dtype == np.bool_
    ):
        return bool(value)
    fail(name, "a bool", value, error=ArgumentTypeError)
