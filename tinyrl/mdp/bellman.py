"""The Bellman backup, greedy policy extraction, and the result object of every solver.

The lecture's Bellman equation (seed 004, with R(s, a, s') and a discount gamma)::

    V*(s) = max_a sum_s' T(s, a, s') [R(s, a, s') + gamma V*(s')]
          = max_a Q(s, a),   Q(s, a) = R(s, a) + gamma sum_s' T(s, a, s') V(s')

where R(s, a) = sum_s' T(s, a, s') R(s, a, s') is the model's ``expected_rewards``. One
*backup* applies the right-hand side once to a guess V; value iteration repeats it.
"""

from dataclasses import dataclass, field

import numpy as np

from .model import SparseMDP, TabularMDP

__all__ = ["Solution", "bellman_backup", "greedy_policy"]

TIE_TOLERANCE = 1e-10   # Q values closer than this count as equal when choosing an action


@dataclass
class Solution:
    """What a solver returns.

    Attributes
    ----------
    V : ndarray of shape (S,)
        State values (0 at terminal states).
    Q : ndarray of shape (S, A)
        Action values, one backup of ``V``: ``Q = R + gamma P V``.
    policy : int ndarray of shape (S,)
        Greedy in ``Q`` (see :func:`greedy_policy`); action 0 at terminal states.
    iterations : int
        Sweeps (value iteration, iterative evaluation) or improvement steps (policy iteration).
    converged : bool
        Whether the stopping rule was met within the iteration budget.
    residuals : ndarray of shape (iterations,)
        The quantity the stopping rule tests, after each iteration (see each solver).
    diverged : bool
        True when the values were proved to grow without bound (only possible with gamma = 1).
    message : str
        Why the solver stopped, in words.
    gamma : float
        The discount used.
    """

    V: np.ndarray
    Q: np.ndarray
    policy: np.ndarray
    iterations: int
    converged: bool
    residuals: np.ndarray = field(repr=False)
    diverged: bool = False
    message: str = ""
    gamma: float = 1.0


def check_mdp(mdp, gamma=None):
    """Check that ``mdp`` is a TabularMDP or SparseMDP and resolve ``gamma`` (None -> mdp.discount)."""
    if not isinstance(mdp, (TabularMDP, SparseMDP)):
        raise TypeError(f"mdp: expected a TabularMDP or SparseMDP, got {type(mdp).__name__}")
    gamma = mdp.discount if gamma is None else float(gamma)
    if not 0.0 <= gamma <= 1.0:
        raise ValueError(f"gamma: expected a number in [0, 1], got {gamma}")
    return gamma


def check_values(V, mdp, name="V"):
    """Return ``V`` as a float64 array of shape (S,), or raise naming the shape."""
    V = np.asarray(V, dtype=np.float64)
    if V.shape != (mdp.n_states,):
        raise ValueError(f"{name}: expected shape ({mdp.n_states},), got {V.shape}")
    return V


def check_policy(policy, mdp):
    """Return ``policy`` as an int array of shape (S,) with actions in [0, A)."""
    policy = np.asarray(policy)
    if policy.shape != (mdp.n_states,) or not np.issubdtype(policy.dtype, np.integer):
        raise ValueError(f"policy: expected an int array of shape ({mdp.n_states},), "
                         f"got {policy.dtype} array of shape {policy.shape}")
    bad = (policy < 0) | (policy >= mdp.n_actions)
    if bad.any():
        s = int(np.argmax(bad))
        raise ValueError(f"policy: expected actions in [0, {mdp.n_actions}), "
                         f"got {int(policy[s])} at state {s}")
    return policy


def bellman_backup(mdp, V, gamma=None, policy=None):
    """One synchronous sweep of the Bellman equation.

    Without a policy, the optimality backup ``(T V)(s) = max_a [R(s,a) + gamma sum_s'
    P(s'|s,a) V(s')]``; with one, the policy's backup ``(T_pi V)(s) = R(s,pi(s)) + gamma
    sum_s' P(s'|s,pi(s)) V(s')``. A terminal state's value is 0 by definition: whatever
    ``V`` holds there is ignored, and the result is 0 there.

    Parameters
    ----------
    mdp : TabularMDP or SparseMDP
    V : array_like of shape (S,)
    gamma : float in [0, 1], optional
        Default ``mdp.discount``.
    policy : int array_like of shape (S,), optional

    Returns
    -------
    V_new : ndarray of shape (S,)

    Examples
    --------
    >>> from tinyrl.mdp import random_mdp
    >>> mdp = random_mdp(4, 2, seed=0)
    >>> bellman_backup(mdp, np.zeros(4)).tolist() == mdp.expected_rewards.max(1).tolist()
    True
    """
    gamma = check_mdp(mdp, gamma)
    V = np.where(mdp.terminal, 0.0, check_values(V, mdp))              # V(terminal) = 0
    if policy is None:
        return mdp.q_values(V, gamma).max(axis=1)
    policy = check_policy(policy, mdp)
    r_pi = mdp.expected_rewards[np.arange(mdp.n_states), policy]          # (S,)
    return r_pi + gamma * mdp.expected_next(V, policy)


def greedy_policy(mdp_or_Q, V=None, gamma=None, *, tie_tolerance=TIE_TOLERANCE):
    """Policy extraction: ``pi(s) = argmax_a Q(s, a)``.

    Ties: every action whose Q value is within ``tie_tolerance`` of the best counts as best,
    and the lowest-numbered of them wins (for GridWorld: up, right, down, left). The
    tolerance keeps round-off from picking between actions that are equal in exact
    arithmetic, so value and policy iteration extract the same policy.

    Parameters
    ----------
    mdp_or_Q : TabularMDP or SparseMDP, or ndarray of shape (S, A)
        A model (then ``V`` is required) or the action values themselves.
    V : array_like of shape (S,), optional
        State values; the policy is greedy in ``Q = R + gamma P V``.
    gamma : float, optional
        Default ``mdp.discount``.
    tie_tolerance : float >= 0

    Returns
    -------
    policy : int ndarray of shape (S,)

    Examples
    --------
    >>> greedy_policy(np.array([[1.0, 2.0], [3.0, 3.0 + 1e-13]])).tolist()
    [1, 0]
    """
    if isinstance(mdp_or_Q, (TabularMDP, SparseMDP)):
        if V is None:
            raise ValueError("V: expected state values of shape (S,) when an MDP is given, got None")
        gamma = check_mdp(mdp_or_Q, gamma)
        Q = mdp_or_Q.q_values(check_values(V, mdp_or_Q), gamma)
    else:
        Q = np.asarray(mdp_or_Q, dtype=np.float64)
        if Q.ndim != 2:
            raise ValueError(f"mdp_or_Q: expected an MDP or Q of shape (S, A), got shape {Q.shape}")
    best = Q.max(axis=1, keepdims=True)                               # (S, 1)
    return np.argmax(Q >= best - tie_tolerance, axis=1)               # first action among the best
