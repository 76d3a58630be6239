"""Value iteration and Q-value iteration (lecture seed 004).

Value iteration starts from V_0 = 0 and applies the Bellman optimality backup to every state::

    V_{k+1}(s) = max_a sum_s' P(s' | s, a) [R(s, a, s') + gamma V_k(s')]

and stops after the first sweep that changes no value by as much as ``tol``,
``max_s |V_{k+1}(s) - V_k(s)| < tol``. For gamma < 1 the backup is a contraction and
V_k -> V*. Beside it: Gauss-Seidel sweeps (:mod:`tinyrl.mdp.sweeps`) and, for gamma = 1,
the proof that the values diverge (:mod:`tinyrl.mdp.divergence`).
"""

import numpy as np

from tinyrl._checks import check_choice
from tinyrl.mdp.bellman import (
    Solution,
    check_loop,
    check_mdp,
    check_values,
    greedy_policy,
    optimality_backup,
    sweep_solution,
)
from tinyrl.mdp.divergence import DivergenceWatch
from tinyrl.mdp.sweeps import gauss_seidel_sweep

__all__ = ["value_iteration", "q_value_iteration", "iterate_backups", "sup_change", "span_change"]


def iterate_backups(
    mdp, V, gamma, *, tol, max_iterations, backup=optimality_backup, residual=None, watch=None
):
    """The loop of value iteration: ``V_k = backup(V_{k-1})`` until ``residual < tol``.

    ``V`` of shape (S,) is V_0 (0 at terminal states); ``backup(mdp, V, gamma)`` is one
    sweep, by default the Bellman optimality backup; ``residual(V_new, V)`` is the stopping
    rule's number, by default :func:`sup_change`; a ``watch``
    (:class:`~tinyrl.mdp.divergence.DivergenceWatch`) may stop the loop early. Returns
    the last iterate V_k, of shape (S,), and the list of the k residuals.
    """
    residual = residual or sup_change
    residuals = []
    for k in range(1, max_iterations + 1):
        V_new = backup(mdp, V, gamma)  # V_k(s) = max_a sum_s' P [R + gamma V_{k-1}(s')]
        residuals.append(residual(V_new, V))  # max_s |V_k(s) - V_{k-1}(s)|
        V = V_new
        if residuals[-1] < tol or (watch is not None and watch.proved(k, V)):
            break
    return V, residuals


def sup_change(V_new, V):
    """The default stopping rule's residual, ``max_s |V_new(s) - V(s)|``."""
    return float(np.abs(V_new - V).max())


def span_change(V_new, V):
    """pymdptoolbox's residual, the span ``max_s d(s) - min_s d(s)`` of ``d = V_new - V``."""
    d = V_new - V
    return float(d.max() - d.min())


def value_iteration(
    mdp, gamma=None, *, tol=1e-8, max_iterations=100_000, in_place=False, criterion="sup", V0=None
) -> Solution:
    """Solve an MDP by value iteration (the module docstring has the algorithm).

    :func:`iterate_backups` from ``V0``: stop at the first sweep k with
    ``residual(V_k, V_{k-1}) < tol``, or when :class:`~tinyrl.mdp.divergence.DivergenceWatch`
    proves divergence (gamma = 1 only, tested after sweeps 8, 16, 32, ...), or after
    ``max_iterations`` sweeps.

    Parameters
    ----------
    mdp : TabularMDP or SparseMDP
    gamma : float in [0, 1], optional
        Default ``mdp.discount``.
    tol : float > 0, default 1e-8
    max_iterations : int >= 1, default 100_000
    in_place : bool, default False
        Gauss-Seidel sweeps (:mod:`tinyrl.mdp.sweeps`): often fewer sweeps, but a Python
        loop over states, so slow on large MDPs.
    criterion : {"sup", "span"}, default "sup"
        The residual: ``"sup"`` is :func:`sup_change`, ``max_s |V_k(s) - V_{k-1}(s)|``;
        for gamma < 1 it guarantees ``max|V_k - V*| <= tol gamma / (1 - gamma)``.
        ``"span"`` is :func:`span_change`, the rule of pymdptoolbox's ValueIteration
        (which uses ``tol = epsilon (1 - gamma) / gamma``).
    V0 : array_like of shape (S,), optional
        Starting values; default 0. Terminal states start (and stay) at 0 regardless.

    Returns
    -------
    Solution
        ``residuals[k-1]`` is the residual after sweep k; ``Q`` is one more backup of the
        final ``V`` and ``policy`` is greedy in it.

    Examples
    --------
    >>> from tinyrl.mdp import random_mdp
    >>> sol = value_iteration(random_mdp(10, 3, seed=0), gamma=0.9, tol=1e-10)
    >>> sol.converged, sol.V.shape, sol.policy.shape
    (True, (10,), (10,))
    """
    gamma = check_mdp(mdp, gamma)
    tol, max_iterations = check_loop(tol, max_iterations)
    residual = {"sup": sup_change, "span": span_change}[
        check_choice("criterion", criterion, ("sup", "span"))
    ]
    sweep = gauss_seidel_sweep if in_place else optimality_backup  # V_k = T V_{k-1}
    V = np.zeros(mdp.n_states) if V0 is None else check_values(V0, mdp, "V0").copy()
    V[mdp.terminal] = 0.0  # terminal values are 0 and stay 0 (they absorb)
    watch = DivergenceWatch(mdp, gamma, tol, max_iterations)
    V, residuals = iterate_backups(
        mdp,
        V,
        gamma,
        tol=tol,
        max_iterations=max_iterations,
        backup=sweep,
        residual=residual,
        watch=watch,
    )
    Q = mdp.q_values(V, gamma)
    return sweep_solution(V, Q, greedy_policy(Q), residuals, tol, gamma, watch.message)


def q_value_iteration(mdp, gamma=None, *, tol=1e-8, max_iterations=100_000) -> Solution:
    """Solve an MDP by iterating the Bellman equation on action values.

    ``Q_{k+1}(s, a) = R(s, a) + gamma sum_s' P(s' | s, a) max_a' Q_k(s', a')`` from Q_0 = 0.
    Stopping rule: the first sweep k with ``max_{s,a} |Q_k - Q_{k-1}| < tol``. Divergence
    with gamma = 1 is detected as in :func:`value_iteration`.

    Parameters
    ----------
    mdp, gamma, tol, max_iterations
        As for :func:`value_iteration`.

    Returns
    -------
    Solution
        ``Q`` is the final iterate, ``V = max_a Q`` and ``policy`` is greedy in ``Q``.

    Examples
    --------
    >>> from tinyrl.mdp import random_mdp
    >>> q_value_iteration(random_mdp(6, 2, seed=1), gamma=0.5).Q.shape
    (6, 2)
    """
    gamma = check_mdp(mdp, gamma)
    tol, max_iterations = check_loop(tol, max_iterations)
    watch = DivergenceWatch(mdp, gamma, tol, max_iterations)
    Q = np.zeros((mdp.n_states, mdp.n_actions))
    residuals = []
    for k in range(1, max_iterations + 1):
        Q_new = mdp.q_values(Q.max(axis=1), gamma)  # (S, A): backup of V = max_a' Q
        residuals.append(sup_change(Q_new, Q))  # max_{s,a} |Q_k - Q_{k-1}|
        Q = Q_new
        if residuals[-1] < tol or watch.proved(k, Q.max(axis=1)):
            break
    return sweep_solution(Q.max(axis=1), Q, greedy_policy(Q), residuals, tol, gamma, watch.message)
