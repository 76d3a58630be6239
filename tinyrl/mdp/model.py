"""Finite Markov decision processes in two forms: dense and sparse.

An MDP of the lectures is a tuple (S, A, P, R, gamma): for each state ``s`` and action
``a`` a distribution ``P(s' | s, a)`` over next states, a reward ``R(s, a, s')`` and a
discount ``gamma``. tinyrl stores it in one of two forms that every solver accepts:

- :class:`TabularMDP` (dense): ``transitions[s, a, s'] = P(s' | s, a)``, shape (S, A, S).
  Simple to read and to build by hand; memory grows as S**2, so a few thousand states at most.
- :class:`~tinyrl.mdp.sparse.SparseMDP` (successor lists, in :mod:`tinyrl.mdp.sparse`):
  for each (s, a) at most K successors,
  ``successors[s, a, k]`` with probability ``probabilities[s, a, k]``, shape (S, A, K). A
  grid world has K <= 4, so a million states fit in memory.

Terminal states absorb, and the model enforces it: whatever rows are given for a terminal
state (they may be left as zeros), the model stores ``P(s | s, a) = 1`` with reward 0 for
every action, so its value is 0 under any discount, including ``gamma = 1``. The caller's
arrays are never modified (the model keeps its own float64 copies).

Both forms expose the same attributes (``n_states``, ``n_actions``, ``discount``,
``terminal``, ``expected_rewards``) and the operations that the solvers need:
``expected_next(V)``, ``q_values(V, gamma)`` (one Bellman backup per (s, a)),
``policy_model(policy)`` and ``successors_within(mask)``.
"""

import numpy as np

from tinyrl._checks import check_gamma
from tinyrl.mdp.validation import check_labels, check_probabilities, check_rewards, check_terminal

__all__ = ["TabularMDP"]


class TabularMDP:
    """A finite MDP in dense form.

    Parameters
    ----------
    transitions : array_like of shape (S, A, S)
        ``transitions[s, a, s2] = P(s2 | s, a)``; each row over ``s2`` sums to 1.
    rewards : array_like of shape (S, A) or (S, A, S)
        ``R(s, a)`` or ``R(s, a, s2)``.
    terminal : bool array of shape (S,), optional
        Absorbing states; their rows are replaced by a self-loop with reward 0.
    discount : float in [0, 1], default 1.0
        The ``gamma`` solvers use when none is given.
    state_labels, action_labels : sequence of length S / A, optional
        Names for plots and printing (e.g. grid cells, ``"up"``).

    Attributes
    ----------
    transitions : ndarray of shape (S, A, S)
    rewards : ndarray of shape (S, A) or (S, A, S)
    expected_rewards : ndarray of shape (S, A)
        ``sum_s2 P(s2 | s, a) R(s, a, s2)``, the reward the Bellman equation uses.
    terminal : ndarray of shape (S,), bool
    n_states, n_actions : int

    Examples
    --------
    >>> P = np.zeros((2, 1, 2)); P[0, 0, 1] = 1.0
    >>> mdp = TabularMDP(P, [[1.0], [0.0]], terminal=[False, True])
    >>> mdp.expected_rewards.ravel().tolist(), mdp.transitions[1, 0].tolist()
    ([1.0, 0.0], [0.0, 1.0])
    """

    def __init__(
        self,
        transitions,
        rewards,
        *,
        terminal=None,
        discount=1.0,
        state_labels=None,
        action_labels=None,
    ):
        P = np.array(transitions, dtype=np.float64)
        if P.ndim != 3 or P.shape[0] != P.shape[2] or 0 in P.shape:
            raise ValueError(f"transitions: expected shape (S, A, S) with S, A >= 1, got {P.shape}")
        S, A, _ = P.shape
        R = check_rewards(rewards, [(S, A), (S, A, S)])
        self.terminal = check_terminal(terminal, S)
        check_probabilities(P, self.terminal, "transitions")
        # Terminal states absorb with reward 0 (enforced, see the module docstring).
        t = self.terminal.nonzero()[0]
        P[t] = 0.0
        P[t, :, t] = 1.0
        R[self.terminal] = 0.0
        self.transitions, self.rewards = P, R
        self.discount = check_gamma(discount, "discount")
        self.n_states, self.n_actions = S, A
        self.state_labels = check_labels(state_labels, S, "state_labels")
        self.action_labels = check_labels(action_labels, A, "action_labels")
        self.expected_rewards = R if R.ndim == 2 else np.einsum("sat,sat->sa", P, R)  # (S, A)

    def __repr__(self):
        return (
            f"TabularMDP(n_states={self.n_states}, n_actions={self.n_actions}, "
            f"terminal={int(self.terminal.sum())}, discount={self.discount})"
        )

    def expected_next(self, V, policy=None):
        """``sum_s2 P(s2 | s, a) V(s2)`` for every (s, a), or for every (s, policy[s]).

        Parameters
        ----------
        V : ndarray of shape (S,)
        policy : int ndarray of shape (S,), optional

        Returns
        -------
        ndarray of shape (S, A), or (S,) when ``policy`` is given
        """
        if policy is None:
            return self.transitions @ V  # (S, A, S) @ (S,) -> (S, A)
        return self.transitions[np.arange(self.n_states), policy] @ V  # (S, S) @ (S,) -> (S,)

    def q_values(self, V, gamma):
        """One Bellman backup per (s, a): ``Q(s,a) = R(s,a) + gamma sum_s2 P(s2|s,a) V(s2)``.

        Parameters
        ----------
        V : ndarray of shape (S,)
        gamma : float

        Returns
        -------
        Q : ndarray of shape (S, A)
        """
        return self.expected_rewards + gamma * self.expected_next(V)

    def policy_model(self, policy):
        """The Markov chain of a deterministic policy: ``P_pi`` (S, S) and ``r_pi`` (S,)."""
        s = np.arange(self.n_states)
        return self.transitions[s, policy], self.expected_rewards[s, policy]

    def successors_within(self, mask, policy=None):
        """Whether every successor with positive probability lies in ``mask``.

        Parameters
        ----------
        mask : bool ndarray of shape (S,)
        policy : int ndarray of shape (S,), optional

        Returns
        -------
        bool ndarray of shape (S, A), or (S,) when ``policy`` is given
        """
        P = self.transitions if policy is None else self.policy_model(policy)[0]
        return ~((P > 0) & ~mask).any(-1)

    def to_sparse(self):
        """The same MDP as a :class:`~tinyrl.mdp.sparse.SparseMDP`, K = the most successors."""
        from tinyrl.mdp.sparse import SparseMDP  # sparse.py builds on this module

        P = self.transitions
        nonzero = P > 0  # (S, A, S)
        K = max(int(nonzero.sum(-1).max()), 1)
        order = np.argsort(~nonzero, axis=-1, kind="stable")[..., :K]  # (S, A, K) successors first
        probabilities = np.take_along_axis(P, order, -1)
        rewards = (
            self.rewards if self.rewards.ndim == 2 else np.take_along_axis(self.rewards, order, -1)
        )
        return SparseMDP(
            order,
            probabilities,
            rewards,
            terminal=self.terminal,
            discount=self.discount,
            state_labels=self.state_labels,
            action_labels=self.action_labels,
        )

    def to_dense(self):
        """Return ``self`` (already dense); lets code call ``to_dense()`` on either form."""
        return self
