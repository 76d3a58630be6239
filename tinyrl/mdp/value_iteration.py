"""Value iteration and Q-value iteration, with a proof of divergence for gamma = 1.

Value iteration (lecture seed 004) starts from V_0 = 0 and repeats the Bellman backup::

    V_{k+1}(s) = max_a sum_s' T(s, a, s') [R(s, a, s') + gamma V_k(s')]

For gamma < 1 the backup is a contraction and V_k -> V*. For gamma = 1 it converges on
episodic MDPs whose policies reach a terminal state, but it can also diverge, e.g. a positive
living reward that an agent collects forever by never leaving. Instead of looping until the
budget runs out, the solvers then *prove* divergence (see :func:`unbounded_states`) and stop.
"""

import numpy as np

from .bellman import Solution, check_mdp, check_values, greedy_policy
from .model import TabularMDP

__all__ = ["value_iteration", "q_value_iteration", "unbounded_states"]

CRITERIA = ("sup", "span")


def _residual(change, criterion):
    """The stopping rule's number: sup-norm ``max|d|`` or span ``max d - min d`` of d = V_k+1 - V_k."""
    if criterion == "sup":
        return float(np.abs(change).max())
    return float(change.max() - change.min())


def _is_check_time(k):
    """Divergence is tested after sweeps 8, 16, 32, ... (cheap next to the sweeps themselves)."""
    return k >= 8 and (k & (k - 1)) == 0


def _closed_subset(mdp, mask, policy=None, max_rounds=64):
    """The largest subset of ``mask`` that no successor leaves (under ``policy``, or under
    every action when None), or None if peeling did not settle within ``max_rounds``."""
    for _ in range(max_rounds):
        inside = mdp.successors_within(mask, policy)                 # (S,) or (S, A)
        keep = mask & (inside if policy is not None else inside.all(axis=1))
        if np.array_equal(keep, mask):
            return mask
        mask = keep
    return None


def unbounded_states(mdp, V, *, threshold):
    """Prove, from one more backup of V, that undiscounted values diverge (gamma = 1).

    Let ``V' = T V`` with greedy policy pi and ``d = V' - V``.

    - Up: if a set C of states is closed under pi (no successor outside C, so no terminal
      is ever reached) and ``d >= threshold`` on C, then by induction every later sweep
      adds at least ``threshold`` on C (``T^m V >= T_pi^m V >= V + m * threshold``), so
      ``V* = +inf`` on C.
    - Down: if C is closed under *every* action and ``d <= -threshold`` on C, every later
      sweep subtracts at least ``threshold`` there, so ``V* = -inf`` on C.

    Parameters
    ----------
    mdp : TabularMDP or SparseMDP
    V : ndarray of shape (S,)
    threshold : float > 0

    Returns
    -------
    up, down : bool ndarrays of shape (S,)
        States proved to go to +inf and to -inf (all False: nothing proved).
    """
    Q = mdp.q_values(V, 1.0)                                          # (S, A)
    change = Q.max(axis=1) - V                                        # (S,)
    live = ~mdp.terminal
    up = _closed_subset(mdp, live & (change >= threshold), Q.argmax(axis=1))
    down = _closed_subset(mdp, live & (change <= -threshold))
    nothing = np.zeros(mdp.n_states, dtype=bool)
    return (nothing if up is None else up), (nothing if down is None else down)


def _divergence_message(mdp, up, down):
    side, states = ("+inf", up) if up.any() else ("-inf", down)
    first = int(np.argmax(states))
    label = f" ({mdp.state_labels[first]})" if mdp.state_labels is not None else ""
    return (f"diverged: with gamma = 1 the values of {int(states.sum())} state(s), e.g. state "
            f"{first}{label}, go to {side}: they never reach a terminal state and every sweep "
            f"changes them by at least the tolerance (use gamma < 1, or a living reward "
            f"that makes leaving worthwhile)")


def _check_stop(mdp, V, residual, k, tol, gamma, last):
    """After sweep k: ("converged" | "diverged" | "budget" | None to go on, message)."""
    if residual < tol:
        return "converged", f"converged: residual {residual:.3g} < tol {tol:g}"
    if gamma == 1.0 and (_is_check_time(k) or last):
        up, down = unbounded_states(mdp, V, threshold=tol)
        if up.any() or down.any():
            return "diverged", _divergence_message(mdp, up, down)
    if last:
        return "budget", f"not converged: residual {residual:.3g} >= tol {tol:g} after {k} sweeps"
    return None, ""


def _gauss_seidel_sweep(mdp, V, gamma):
    """One in-place sweep: each V(s) is updated using the values already updated this sweep.

    Sequential by nature, so a Python loop over the states: for teaching and small MDPs.
    """
    if isinstance(mdp, TabularMDP):
        def expected_next(s):
            return mdp.transitions[s] @ V                                       # (A,)
    else:
        probabilities, successors = mdp.probabilities, mdp.successors
        def expected_next(s):
            return (probabilities[s] * V[successors[s]]).sum(-1)                # (A,)
    rewards = mdp.expected_rewards                                              # (S, A)
    for s in range(mdp.n_states):
        V[s] = np.max(rewards[s] + gamma * expected_next(s))
    return V


def _check_options(tol, max_iterations, criterion):
    if not tol > 0:
        raise ValueError(f"tol: expected a positive number, got {tol!r}")
    if int(max_iterations) != max_iterations or max_iterations < 1:
        raise ValueError(f"max_iterations: expected an integer >= 1, got {max_iterations!r}")
    if criterion not in CRITERIA:
        raise ValueError(f"criterion: expected one of {CRITERIA}, got {criterion!r}")


def value_iteration(mdp, gamma=None, *, tol=1e-8, max_iterations=100_000, in_place=False,
                    criterion="sup", V0=None):
    """Solve an MDP by value iteration.

    Stopping rule: stop after the first sweep k with ``residual_k < tol``, where ``residual_k``
    is, for ``criterion="sup"`` (default), ``max_s |V_k(s) - V_{k-1}(s)|``; for
    ``criterion="span"`` it is ``max_s d(s) - min_s d(s)`` with ``d = V_k - V_{k-1}``, the
    rule of pymdptoolbox's ValueIteration (which uses ``tol = epsilon (1 - gamma) / gamma``).
    For gamma < 1 the sup rule guarantees ``max|V_k - V*| <= tol gamma / (1 - gamma)``.
    With gamma = 1, divergence is tested after sweeps 8, 16, 32, ... by
    :func:`unbounded_states`; if proved, the solver stops with ``diverged=True``.

    Parameters
    ----------
    mdp : TabularMDP or SparseMDP
    gamma : float in [0, 1], optional
        Default ``mdp.discount``.
    tol : float > 0, default 1e-8
    max_iterations : int >= 1, default 100_000
    in_place : bool, default False
        Gauss-Seidel sweeps (each update uses the values already updated in this sweep);
        often fewer sweeps, but a Python loop over states, so slow on large MDPs.
    criterion : {"sup", "span"}, default "sup"
    V0 : array_like of shape (S,), optional
        Starting values; default 0. Terminal states start (and stay) at 0 regardless.

    Returns
    -------
    Solution
        ``residuals[k-1]`` is the stopping rule's residual after sweep k; ``Q`` is one
        more backup of the final ``V`` and ``policy`` is greedy in it.

    Examples
    --------
    >>> from tinyrl.mdp import random_mdp
    >>> sol = value_iteration(random_mdp(10, 3, seed=0), gamma=0.9, tol=1e-10)
    >>> sol.converged, sol.V.shape, sol.policy.shape
    (True, (10,), (10,))
    """
    gamma = check_mdp(mdp, gamma)
    _check_options(tol, max_iterations, criterion)
    V = np.zeros(mdp.n_states) if V0 is None else check_values(V0, mdp, "V0").copy()
    V[mdp.terminal] = 0.0                       # terminal values are 0 and stay 0 (they absorb)
    residuals = []
    for k in range(1, int(max_iterations) + 1):
        V_old = V.copy() if in_place else V
        V = _gauss_seidel_sweep(mdp, V, gamma) if in_place else mdp.q_values(V, gamma).max(axis=1)
        residuals.append(_residual(V - V_old, criterion))
        status, message = _check_stop(mdp, V, residuals[-1], k, tol, gamma, k == max_iterations)
        if status:
            break
    Q = mdp.q_values(V, gamma)
    return Solution(V=V, Q=Q, policy=greedy_policy(Q), iterations=k,
                    converged=status == "converged", residuals=np.array(residuals),
                    diverged=status == "diverged", message=message, gamma=gamma)


def q_value_iteration(mdp, gamma=None, *, tol=1e-8, max_iterations=100_000):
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
    _check_options(tol, max_iterations, "sup")
    Q = np.zeros((mdp.n_states, mdp.n_actions))
    residuals = []
    for k in range(1, int(max_iterations) + 1):
        Q_new = mdp.q_values(Q.max(axis=1), gamma)          # (S, A): backup of V = max_a' Q
        residuals.append(float(np.abs(Q_new - Q).max()))
        Q = Q_new
        status, message = _check_stop(mdp, Q.max(axis=1), residuals[-1], k, tol, gamma,
                                      k == max_iterations)
        if status:
            break
    return Solution(V=Q.max(axis=1), Q=Q, policy=greedy_policy(Q), iterations=k,
                    converged=status == "converged", residuals=np.array(residuals),
                    diverged=status == "diverged", message=message, gamma=gamma)
