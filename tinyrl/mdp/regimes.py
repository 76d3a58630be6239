"""The policy phase diagram: where does the optimal policy change as a parameter moves?

The lecture's 4x3 room (seed 000) shows four optimal policies for four living rewards
(-2, -0.1, -0.04, +0.01). :func:`policy_regimes` finds *every* living reward (or any other
scalar parameter) at which the optimal policy changes, by bisection, and the policy in
each interval between two changes. Where the values diverge (gamma = 1 and a reward that
an agent can collect forever) the interval is reported as diverged rather than solved.
"""

from dataclasses import dataclass

import numpy as np

from tinyrl._checks import check_int, check_number
from tinyrl.mdp.policy_iteration import policy_iteration
from tinyrl.mdp.value_iteration import value_iteration

__all__ = ["Regime", "policy_regimes", "solve_exactly"]


@dataclass
class Regime:
    """One interval of the parameter over which the optimal policy stays the same.

    Attributes
    ----------
    low, high : float
        The interval; inner ends are change points, known to within the bisection's ``xtol``.
    policy : int ndarray of shape (S,)
        The optimal policy in the interval (for a diverged interval: the greedy policy when
        divergence was proved, e.g. "never leave").
    diverged : bool
        True when the values diverge throughout the interval.
    """

    low: float
    high: float
    policy: np.ndarray
    diverged: bool = False


def solve_exactly(mdp):
    """Value iteration to find the optimal policy, then policy iteration to make it exact.

    Returns the :class:`~tinyrl.mdp.Solution` of policy iteration (exact values and a
    policy free of the tolerance of value iteration), or value iteration's when it diverged.
    """
    sol = value_iteration(mdp, tol=1e-10)
    if sol.diverged or not sol.converged:
        return sol
    return policy_iteration(mdp, policy=sol.policy)


def _key(sol):
    """What must stay equal within one regime: the policy, or the fact of divergence."""
    return ("diverged",) if sol.diverged else tuple(sol.policy.tolist())


def policy_regimes(mdp_for, low, high, *, n_grid=33, xtol=1e-6, solve=solve_exactly):
    """Find by bisection every parameter value in [low, high] where the optimal policy changes.

    The parameter is first sampled at ``n_grid`` evenly spaced points; between any two
    neighbouring samples with different policies, bisection narrows the change down to an
    interval shorter than ``xtol`` (splitting further when the middle shows a third policy).
    A regime narrower than the grid spacing that starts and ends with the same policy on
    both sides can be missed: raise ``n_grid`` to look closer.

    Parameters
    ----------
    mdp_for : callable float -> TabularMDP or SparseMDP
        The MDP for one parameter value, e.g.
        ``lambda r: make("GridWorld-v0", living_reward=r).unwrapped.mdp()``.
    low, high : float, low < high
    n_grid : int >= 2, default 33
    xtol : float > 0, default 1e-6
    solve : callable MDP -> Solution, default :func:`solve_exactly`

    Returns
    -------
    list of Regime
        In increasing order of the parameter, covering [low, high]; neighbours differ.

    Raises
    ------
    RuntimeError
        If ``solve`` neither converges nor proves divergence at some parameter value.

    Examples
    --------
    >>> from tinyrl.mdp import random_mdp, TabularMDP
    >>> base = random_mdp(4, 2, seed=0, discount=0.9)
    >>> def mdp_for(x):   # action 1 gets a bonus x
    ...     return TabularMDP(base.transitions, base.expected_rewards + [0.0, x], discount=0.9)
    >>> regimes = policy_regimes(mdp_for, -3.0, 3.0)
    >>> regimes[0].policy.tolist(), regimes[-1].policy.tolist()
    ([0, 0, 0, 0], [1, 1, 1, 1])
    """
    low = check_number("low", low)
    high = check_number("high", high)
    if not low < high:
        raise ValueError(f"low, high: expected low < high, got low={low!r}, high={high!r}")
    n_grid = check_int("n_grid", n_grid, low=2)
    xtol = check_number("xtol", xtol, low=0, low_open=True)
    solved = {}

    def at(x):
        if x not in solved:
            sol = solve(mdp_for(float(x)))
            if not (sol.converged or sol.diverged):  # an unsettled policy is no regime
                raise RuntimeError(f"policy_regimes: no solution at parameter {x!r}: {sol.message}")
            solved[x] = sol
        return solved[x]

    def changes(a, b):
        """Change points in (a, b), whose ends have different policies, left to right."""
        if b - a <= xtol:
            return [(a, b)]
        m = (a + b) / 2
        left, right = _key(at(m)) != _key(at(a)), _key(at(m)) != _key(at(b))
        return (changes(a, m) if left else []) + (changes(m, b) if right else [])

    grid = np.linspace(low, high, int(n_grid)).tolist()
    brackets = []
    for a, b in zip(grid[:-1], grid[1:]):
        if _key(at(a)) != _key(at(b)):
            brackets += changes(a, b)
    regimes, start = [], float(low)
    for a, b in brackets + [(high, high)]:
        sol = at(a)
        end = float(high) if a == high else (a + b) / 2
        regimes.append(
            Regime(low=start, high=end, policy=sol.policy.copy(), diverged=bool(sol.diverged))
        )
        start = end
    return regimes
