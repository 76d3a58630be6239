"""The Bellman backups, greedy policy extraction, and the result object of every solver.

The lecture's Bellman equation (seed 004, with R(s, a, s') and a discount gamma)::

    V*(s) = max_a sum_s' P(s' | s, a) [R(s, a, s') + gamma V*(s')]
          = max_a Q(s, a),   Q(s, a) = R(s, a) + gamma sum_s' P(s' | s, a) V(s')

where R(s, a) = sum_s' P(s' | s, a) R(s, a, s') is the model's ``expected_rewards`` and
``mdp.q_values(V, gamma)`` computes Q for every (s, a) at once. One *backup* applies the
right-hand side once to a guess V; value iteration repeats :func:`optimality_backup`,
iterative policy evaluation repeats :func:`policy_backup`.
"""

from dataclasses import dataclass, field
from enum import Enum

import numpy as np

from tinyrl._checks import (
    ArgumentTypeError,
    check_finite_array,
    check_gamma,
    check_int,
    check_number,
    fail,
)
from tinyrl.mdp.model import TabularMDP
from tinyrl.mdp.sparse import SparseMDP

__all__ = ["Solution", "bellman_backup", "greedy_policy", "optimality_backup", "policy_backup"]

TIE_TOLERANCE = 1e-10  # Q values closer than this count as equal when choosing an action


def optimality_backup(mdp, V, gamma):
    """``(T V)(s) = max_a [R(s, a) + gamma sum_s' P(s' | s, a) V(s')]``, shape (S,).

    Unchecked (see :func:`bellman_backup`): ``V`` of shape (S,), 0 at terminal states.
    """
    Q = mdp.q_values(V, gamma)  # (S, A): R(s, a) + gamma sum_s' P(s' | s, a) V(s')
    return Q.max(axis=1)


def policy_backup(mdp, V, gamma, policy):
    """``(T_pi V)(s) = R(s, pi(s)) + gamma sum_s' P(s' | s, pi(s)) V(s')``, shape (S,).

    Unchecked (see :func:`bellman_backup`): ``V`` of shape (S,), 0 at terminal states,
    ``policy`` an int array of shape (S,).
    """
    r_pi = mdp.expected_rewards[np.arange(mdp.n_states), policy]  # (S,)
    return r_pi + gamma * mdp.expected_next(V, policy)  # sum_s' P(s' | s, pi(s)) V(s')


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
    tie_tolerance = check_number("tie_tolerance", tie_tolerance, low=0)
    if isinstance(mdp_or_Q, (TabularMDP, SparseMDP)):
        if V is None:
            fail("V", "state values of shape (S,) when an MDP is given", None)
        gamma = check_mdp(mdp_or_Q, gamma)
        Q = mdp_or_Q.q_values(check_values(V, mdp_or_Q), gamma)
    else:
        Q = check_finite_array("mdp_or_Q", mdp_or_Q, shape=(None, None))  # (S, A)
    best = Q.max(axis=1, keepdims=True)  # (S, 1)
    return np.argmax(Q >= best - tie_tolerance, axis=1)  # first action among the best


def bellman_backup(mdp, V, gamma=None, policy=None):
    """One synchronous sweep of the Bellman equation, with its arguments checked.

    Without a policy, the optimality backup :func:`optimality_backup` ``(T V)(s) = max_a
    [R(s,a) + gamma sum_s' P(s'|s,a) V(s')]``; with one, the policy's backup
    :func:`policy_backup` ``(T_pi V)(s) = R(s,pi(s)) + gamma sum_s' P(s'|s,pi(s)) V(s')``.
    A terminal state's value is 0 by definition: whatever ``V`` holds there is ignored,
    and the result is 0 there.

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
    V = np.where(mdp.terminal, 0.0, check_values(V, mdp))  # V(terminal) = 0
    if policy is None:
        return optimality_backup(mdp, V, gamma)
    return policy_backup(mdp, V, gamma, check_policy(policy, mdp))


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


class Stop(Enum):
    """Why an iterative solver stopped."""

    CONVERGED = "converged"  # the stopping rule was met
    DIVERGED = "diverged"  # the values were proved to grow without bound
    BUDGET = "not converged"  # max_iterations sweeps were done first


def sweep_solution(V, Q, policy, residuals, tol, gamma, divergence=None):
    """The :class:`Solution` of a solver that swept until ``residuals[-1] < tol``, until a
    proof of divergence (``divergence``, its message), or to the end of its budget."""
    k, last = len(residuals), residuals[-1]
    stop = Stop.CONVERGED if last < tol else Stop.BUDGET if divergence is None else Stop.DIVERGED
    message = {
        Stop.CONVERGED: f"converged: residual {last:.3g} < tol {tol:g}",
        Stop.DIVERGED: divergence,
        Stop.BUDGET: f"not converged: residual {last:.3g} >= tol {tol:g} after {k} sweeps",
    }
    return Solution(
        V=V,
        Q=Q,
        policy=policy,
        iterations=k,
        converged=stop is Stop.CONVERGED,
        residuals=np.array(residuals),
        diverged=stop is Stop.DIVERGED,
        message=message[stop],
        gamma=gamma,
    )


def check_loop(tol, max_iterations):
    """The stopping rule's arguments: ``tol > 0`` and ``max_iterations >= 1``, checked."""
    return (
        check_number("tol", tol, low=0, low_open=True),
        check_int("max_iterations", max_iterations, low=1),
    )


def check_mdp(mdp, gamma=None):
    """Check ``mdp`` (a TabularMDP or SparseMDP) and resolve ``gamma`` (None: ``mdp.discount``)."""
    if not isinstance(mdp, (TabularMDP, SparseMDP)):
        fail("mdp", "a TabularMDP or SparseMDP", mdp, error=ArgumentTypeError)
    return mdp.discount if gamma is None else check_gamma(gamma)


def check_values(V, mdp, name="V"):
    """Return ``V`` as a finite float64 array of shape (S,), or raise naming what is wrong."""
    return check_finite_array(name, V, shape=(mdp.n_states,))


def check_policy(policy, mdp):
    """Return ``policy`` as an int array of shape (S,) with actions in [0, A)."""
    policy = np.asarray(policy)
    if policy.shape != (mdp.n_states,) or not np.issubdtype(policy.dtype, np.integer):
        raise ValueError(
            f"policy: expected an int array of shape ({mdp.n_states},), "
            f"got {policy.dtype} array of shape {policy.shape}"
        )
    bad = (policy < 0) | (policy >= mdp.n_actions)
    if bad.any():
        s = int(np.argmax(bad))
        raise ValueError(
            f"policy: expected actions in [0, {mdp.n_actions}), got {int(policy[s])} at state {s}"
        )
    return policy
