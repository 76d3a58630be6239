"""Checks of the arrays that define an MDP, with errors that name the first bad (s, a).

Used by :mod:`tinyrl.mdp.model` when a :class:`TabularMDP` or :class:`SparseMDP` is built.
"""

import numpy as np

ROW_TOLERANCE = 1e-9  # |sum_s' P(s'|s,a) - 1| allowed before a row is rejected


def first_bad(mask):
    """Return the first (s, a) index where ``mask`` of shape (S, A) is True, as a tuple."""
    s, a = np.argwhere(mask)[0]
    return int(s), int(a)


def check_terminal(terminal, n_states):
    if terminal is None:
        return np.zeros(n_states, dtype=bool)
    terminal = np.asarray(terminal)
    if terminal.shape != (n_states,) or terminal.dtype != bool:
        raise ValueError(
            f"terminal: expected a bool array of shape ({n_states},), "
            f"got {terminal.dtype} array of shape {terminal.shape}"
        )
    return terminal.copy()


def check_labels(labels, n, name):
    if labels is None:
        return None
    labels = list(labels)
    if len(labels) != n:
        raise ValueError(f"{name}: expected {n} labels, got {len(labels)}")
    return labels


def check_probabilities(probabilities, terminal, name):
    """Check non-negative rows summing to 1 on non-terminal states; name the first bad (s, a)."""
    if not np.all(np.isfinite(probabilities)):
        s, a = first_bad(~np.isfinite(probabilities).all(-1))
        bad = probabilities[s, a][~np.isfinite(probabilities[s, a])][0]
        raise ValueError(f"{name}: expected finite probabilities, got {bad} at (s, a) = ({s}, {a})")
    live = ~terminal[:, None]  # (S, 1)
    negative = (probabilities < 0).any(-1) & live  # (S, A)
    if negative.any():
        s, a = first_bad(negative)
        raise ValueError(
            f"{name}: expected non-negative probabilities, got "
            f"min {probabilities[s, a].min():.3g} at (s, a) = ({s}, {a})"
        )
    sums = probabilities.sum(-1)  # (S, A)
    off = (np.abs(sums - 1.0) > ROW_TOLERANCE) & live
    if off.any():
        s, a = first_bad(off)
        raise ValueError(
            f"{name}: expected each row to sum to 1 (within {ROW_TOLERANCE:g}), "
            f"got {float(sums[s, a])!r} at (s, a) = ({s}, {a})"
        )


def slot_major(x, dtype):
    """A C-ordered copy of ``x`` (S, A, K) laid out as (K, A, S), returned as an (S, A, K) view."""
    return np.array(np.asarray(x).T, dtype=dtype, order="C").T


def check_rewards(rewards, shapes, as_slots=False, name="rewards"):
    """A float64 copy of ``rewards`` (slot-major if asked and 3-D), of checked shape, finite."""
    rewards = np.asarray(rewards)
    if rewards.shape not in shapes:
        raise ValueError(
            f"{name}: expected shape {' or '.join(map(str, shapes))}, got {rewards.shape}"
        )
    rewards = (
        slot_major(rewards, np.float64)
        if as_slots and rewards.ndim == 3
        else np.array(rewards, dtype=np.float64)
    )
    if not np.all(np.isfinite(rewards)):
        raise ValueError(
            f"{name}: expected finite rewards, got {rewards[~np.isfinite(rewards)][0]}"
        )
    return rewards
