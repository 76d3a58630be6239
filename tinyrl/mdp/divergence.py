"""Undiscounted values that are infinite: states that never reach a terminal, and a proof.

With gamma = 1 a value is a sum of rewards with no discount, so it is finite only if the
agent eventually reaches a terminal state or stops collecting reward. Both solvers meet
the same set, the states that never reach a terminal:

- :func:`closed_subset` finds the largest set C of states that no successor leaves (under
  one policy, or under every action). From C no terminal is ever reached.
- :func:`unbounded_states` uses it to *prove*, from one more backup, that value iteration
  diverges (so :func:`~tinyrl.mdp.value_iteration` stops instead of looping until its
  budget runs out); :class:`DivergenceWatch` schedules that test during the sweeps.
- :func:`never_terminating` lets exact policy evaluation give such a set the value 0, or
  refuse a policy that collects reward there forever.
"""

import numpy as np

__all__ = ["closed_subset", "unbounded_states", "never_terminating", "DivergenceWatch"]

MAX_PROOF_ROUNDS = 64  # peeling rounds tried by a proof before it gives up (cheap, retried)


def closed_subset(mdp, mask, policy=None, max_rounds=None):
    """The largest subset of ``mask`` that no successor leaves.

    Repeatedly drop the states with a successor (of positive probability) outside the set,
    under ``policy``, or under *every* action when ``policy`` is None, until nothing
    changes (at most S rounds).

    Parameters
    ----------
    mdp : TabularMDP or SparseMDP
    mask : bool ndarray of shape (S,)
        The states to start from.
    policy : int ndarray of shape (S,), optional
    max_rounds : int, optional
        Give up (return None) if the set has not settled after this many rounds.

    Returns
    -------
    bool ndarray of shape (S,), or None
    """
    rounds = 0
    while max_rounds is None or rounds < max_rounds:
        inside = mdp.successors_within(mask, policy)  # (S,) or (S, A)
        keep = mask & (inside if policy is not None else inside.all(axis=1))
        if np.array_equal(keep, mask):
            return mask
        mask, rounds = keep, rounds + 1
    return None


def never_terminating(mdp, policy):
    """States from which ``policy`` never reaches a terminal state: bool ndarray of shape (S,)."""
    return closed_subset(mdp, ~mdp.terminal, policy)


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
    Q = mdp.q_values(V, 1.0)  # (S, A)
    change = Q.max(axis=1) - V  # (S,)
    live = ~mdp.terminal
    up = closed_subset(mdp, live & (change >= threshold), Q.argmax(axis=1), MAX_PROOF_ROUNDS)
    down = closed_subset(mdp, live & (change <= -threshold), None, MAX_PROOF_ROUNDS)
    nothing = np.zeros(mdp.n_states, dtype=bool)
    return (nothing if up is None else up), (nothing if down is None else down)


def divergence_message(mdp, up, down):
    """Why the solver stopped, in words, for the states proved to go to +inf (or -inf)."""
    side, states = ("+inf", up) if up.any() else ("-inf", down)
    first = int(np.argmax(states))
    label = f" ({mdp.state_labels[first]})" if mdp.state_labels is not None else ""
    return (
        f"diverged: with gamma = 1 the values of {int(states.sum())} state(s), e.g. state "
        f"{first}{label}, go to {side}: they never reach a terminal state and every sweep "
        f"changes them by at least the tolerance (use gamma < 1, or a living reward "
        f"that makes leaving worthwhile)"
    )


class DivergenceWatch:
    """When to test for divergence during value iteration, and what it found.

    With gamma = 1, :func:`unbounded_states` is tried after sweeps 8, 16, 32, ... and after
    the last sweep of the budget (cheap next to the sweeps themselves); with gamma < 1 never.

    Parameters
    ----------
    mdp : TabularMDP or SparseMDP
    gamma : float
    tol : float
        The solver's tolerance: the least change per sweep that counts as growth.
    max_iterations : int
        The solver's budget of sweeps.

    Attributes
    ----------
    message : str or None
        Set (to :func:`divergence_message`) once divergence is proved.
    """

    def __init__(self, mdp, gamma, tol, max_iterations):
        self.mdp, self.tol, self.max_iterations = mdp, tol, max_iterations
        self.active = gamma == 1.0
        self.message = None

    def proved(self, k, V):
        """After sweep k with values V: True if divergence is now proved."""
        check_time = k >= 8 and (k & (k - 1)) == 0  # a power of two
        if not self.active or not (check_time or k == self.max_iterations):
            return False
        up, down = unbounded_states(self.mdp, V, threshold=self.tol)
        if up.any() or down.any():
            self.message = divergence_message(self.mdp, up, down)
            return True
        return False
