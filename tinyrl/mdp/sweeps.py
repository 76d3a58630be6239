"""Gauss-Seidel sweeps: value iteration that uses each new value as soon as it is computed.

The synchronous backup :func:`~tinyrl.mdp.bellman.optimality_backup` computes every
``V_{k+1}(s)`` from ``V_k``. A Gauss-Seidel (in-place) sweep visits the states in order and
lets ``V(s)`` see the values already updated in this sweep::

    for s = 0, 1, ..., S - 1:   V(s) <- max_a [R(s, a) + gamma sum_s' P(s' | s, a) V(s')]

It has the same fixed point V* and often needs fewer sweeps, but it is sequential by
nature: a Python loop over the states, so for teaching and small MDPs
(``value_iteration(..., in_place=True)``). ``tests/mdp/test_sweeps.py`` holds it to the
synchronous backup.
"""

import numpy as np

from tinyrl.mdp.model import TabularMDP

__all__ = ["gauss_seidel_sweep"]


def gauss_seidel_sweep(mdp, V, gamma):
    """One in-place (Gauss-Seidel) sweep over the states, in index order.

    Parameters
    ----------
    mdp : TabularMDP or SparseMDP
    V : ndarray of shape (S,)
        The values before the sweep (not modified), 0 at terminal states.
    gamma : float

    Returns
    -------
    V_new : ndarray of shape (S,)
    """
    V = V.copy()
    if isinstance(mdp, TabularMDP):

        def expected_next(s):
            return mdp.transitions[s] @ V  # (A,)
    else:
        probabilities, successors = mdp.probabilities, mdp.successors

        def expected_next(s):
            return (probabilities[s] * V[successors[s]]).sum(-1)  # (A,)

    rewards = mdp.expected_rewards  # (S, A)
    for s in range(mdp.n_states):
        V[s] = np.max(rewards[s] + gamma * expected_next(s))
    return V
