"""Policy evaluation (exact and iterative) and policy iteration.

Policy evaluation computes the value of one fixed policy pi, the solution of the linear
Bellman equation (lecture seed 002, "reward from the strategy" U^pi)::

    V^pi(s) = R(s, pi(s)) + gamma sum_s' P(s' | s, pi(s)) V^pi(s')   i.e. (I - gamma P_pi) V = r_pi

either by solving the linear system (:func:`evaluate_exactly`) or by repeating the backup
``V_{k+1} = r_pi + gamma P_pi V_k`` from V_0 = 0 (:func:`evaluate_iteratively`). Policy
iteration alternates evaluation and greedy improvement
``pi_{t+1}(s) = argmax_a Q^{pi_t}(s, a)`` until the policy no longer changes.
"""

import numpy as np

from tinyrl._checks import check_choice, check_int
from tinyrl.mdp.bellman import (
    TIE_TOLERANCE,
    Solution,
    check_loop,
    check_mdp,
    check_policy,
    greedy_policy,
    policy_backup,
    sweep_solution,
)
from tinyrl.mdp.divergence import never_terminating
from tinyrl.mdp.value_iteration import iterate_backups

__all__ = ["policy_evaluation", "policy_iteration", "evaluate_exactly", "evaluate_iteratively"]

METHODS = ("exact", "iterative")
MAX_EXACT_STATES = 20_000  # a dense (S, S) solve beyond this needs gigabytes


def evaluate_exactly(P_pi, r_pi, gamma):
    """``V = (I - gamma P_pi)^-1 r_pi``, the solution of ``V = r_pi + gamma P_pi V``.

    ``P_pi`` of shape (n, n) and ``r_pi`` of shape (n,) over the states whose value is
    unknown (terminal states, whose value is 0, left out). Returns V of shape (n,).
    """
    A = np.eye(len(r_pi)) - gamma * P_pi  # (n, n)
    return np.linalg.solve(A, r_pi)


def evaluate_iteratively(mdp, policy, gamma, *, tol, max_iterations):
    """``V_{k+1}(s) = R(s, pi(s)) + gamma sum_s' P(s' | s, pi(s)) V_k(s')`` from V_0 = 0.

    Until ``max_s |V_{k+1}(s) - V_k(s)| < tol``: the loop of value iteration with the
    policy's backup ``T_pi``. Returns the last V, shape (S,), and the list of residuals.
    """

    def backup(mdp, V, gamma):
        return policy_backup(mdp, V, gamma, policy)  # T_pi V

    return iterate_backups(
        mdp, np.zeros(mdp.n_states), gamma, tol=tol, max_iterations=max_iterations, backup=backup
    )


def _solve_exact(mdp, policy, gamma):
    """:func:`evaluate_exactly` on the states whose value is not fixed at 0."""
    P_pi, r_pi = mdp.policy_model(policy)  # (S, S), (S,)
    zero = mdp.terminal.copy()
    if gamma == 1.0:
        # Undiscounted, a closed set that never terminates has a finite value only if it
        # collects no reward there; then its value is 0, like a terminal state.
        closed = never_terminating(mdp, policy)
        if np.any(r_pi[closed] != 0):
            s = int(np.argmax(closed & (r_pi != 0)))
            raise ValueError(
                f"policy: with gamma = 1 its value is not finite: from state {s} it never "
                f"reaches a terminal state but collects reward {r_pi[s]:g} per step "
                f"(use gamma < 1, or start policy iteration from a policy that terminates)"
            )
        zero |= closed
    live = ~zero
    V = np.zeros(mdp.n_states)
    V[live] = evaluate_exactly(P_pi[np.ix_(live, live)], r_pi[live], gamma)
    return V


def policy_evaluation(
    mdp, policy, gamma=None, *, method="exact", tol=1e-10, max_iterations=100_000
):
    """The value ``V^pi`` of a deterministic policy.

    - ``method="exact"``: solves ``(I - gamma P_pi) V = r_pi`` with ``V = 0`` at terminal
      states (dense, so at most 20 000 states). With gamma = 1 a policy that never
      terminates from some state must collect no reward there (its value is then 0);
      otherwise a ValueError says so.
    - ``method="iterative"``: repeats ``V <- r_pi + gamma P_pi V`` from 0 and stops at the
      first sweep with ``max_s |V_k(s) - V_{k-1}(s)| < tol``.

    Parameters
    ----------
    mdp : TabularMDP or SparseMDP
    policy : int array_like of shape (S,)
    gamma : float in [0, 1], optional
        Default ``mdp.discount``.
    method : {"exact", "iterative"}, default "exact"
    tol : float > 0, default 1e-10
        Only for ``"iterative"``.
    max_iterations : int >= 1, default 100_000
        Only for ``"iterative"``.

    Returns
    -------
    Solution
        ``V`` = V^pi, ``Q`` = Q^pi, ``policy`` the policy evaluated; for ``"exact"``,
        ``iterations`` is 1 and ``residuals`` is empty.

    Examples
    --------
    >>> from tinyrl.mdp import random_mdp
    >>> mdp = random_mdp(8, 2, seed=0)
    >>> pi = np.zeros(8, dtype=int)
    >>> a = policy_evaluation(mdp, pi).V; b = policy_evaluation(mdp, pi, method="iterative").V
    >>> bool(np.abs(a - b).max() < 1e-8)
    True
    """
    gamma = check_mdp(mdp, gamma)
    policy = check_policy(policy, mdp)
    method = check_choice("method", method, METHODS)
    tol, max_iterations = check_loop(tol, max_iterations)
    if method == "exact":
        if mdp.n_states > MAX_EXACT_STATES:
            raise ValueError(
                f"method: 'exact' solves a dense system, at most "
                f"{MAX_EXACT_STATES} states, got {mdp.n_states}; use 'iterative'"
            )
        V = _solve_exact(mdp, policy, gamma)
        return Solution(
            V=V,
            Q=mdp.q_values(V, gamma),
            policy=policy,
            iterations=1,
            converged=True,
            residuals=np.zeros(0),
            message="solved exactly",
            gamma=gamma,
        )
    V, residuals = evaluate_iteratively(mdp, policy, gamma, tol=tol, max_iterations=max_iterations)
    return sweep_solution(V, mdp.q_values(V, gamma), policy, residuals, tol, gamma)


def policy_iteration(
    mdp, gamma=None, *, policy=None, evaluation="exact", tol=1e-10, max_iterations=1_000
):
    """Solve an MDP by policy iteration.

    Each step evaluates the current policy and improves it greedily; a state keeps its
    action unless another is better by more than the tie tolerance of
    :func:`greedy_policy` (so ties cannot make it cycle). Stops when no action changes.

    Parameters
    ----------
    mdp : TabularMDP or SparseMDP
    gamma : float in [0, 1], optional
        Default ``mdp.discount``.
    policy : int array_like of shape (S,), optional
        The starting policy; default greedy in the one-step rewards ``R(s, a)``. With
        gamma = 1 it must reach a terminal state (see :func:`policy_evaluation`).
    evaluation : {"exact", "iterative"}, default "exact"
    tol : float > 0, default 1e-10
        For iterative evaluation.
    max_iterations : int >= 1, default 1_000
        Improvement steps at most.

    Returns
    -------
    Solution
        ``iterations`` counts improvement steps (the last one finds the policy stable);
        ``residuals[t]`` is the number of states whose action changed at step t + 1.

    Examples
    --------
    >>> from tinyrl.mdp import random_mdp, value_iteration
    >>> mdp = random_mdp(20, 3, seed=0)
    >>> pi = policy_iteration(mdp)
    >>> pi.converged, bool((pi.policy == value_iteration(mdp, tol=1e-12).policy).all())
    (True, True)
    """
    gamma = check_mdp(mdp, gamma)
    check_choice("evaluation", evaluation, METHODS)
    max_iterations = check_int("max_iterations", max_iterations, low=1)
    current = (
        greedy_policy(mdp.expected_rewards) if policy is None else check_policy(policy, mdp).copy()
    )
    changes, converged = [], False
    for t in range(1, max_iterations + 1):
        sol = policy_evaluation(mdp, current, gamma, method=evaluation, tol=tol)
        improved = greedy_policy(sol.Q)  # (S,)
        s = np.arange(mdp.n_states)
        keep = sol.Q[s, current] >= sol.Q[s, improved] - TIE_TOLERANCE  # no strict gain
        improved[keep] = current[keep]
        changes.append(int((improved != current).sum()))
        if changes[-1] == 0:
            converged = True
            break
        current = improved
    message = (
        f"converged: policy stable after {t} improvement steps"
        if converged
        else f"not converged: {changes[-1]} actions still changing after {t} steps"
    )
    return Solution(
        V=sol.V,
        Q=sol.Q,
        policy=current,
        iterations=t,
        converged=converged,
        residuals=np.array(changes),
        message=message,
        gamma=gamma,
    )
