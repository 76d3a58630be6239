"""The sparse form of a finite MDP: successor lists, laid out for fast sweeps.

:class:`SparseMDP` holds the same MDP as :class:`~tinyrl.mdp.model.TabularMDP` (whose
docstring has the conventions) as at most K successors per (s, a): ``successors[s, a, k]``
with probability ``probabilities[s, a, k]``, shape (S, A, K). A grid world has K <= 4, so a
million states fit in memory, and one Bellman backup costs S * A * K operations instead of
S * A * S. ``to_dense()`` gives the dense model back (duplicates add up).

The arrays are stored slot-major, (K, A, S) in memory, so that a sweep is K gathers and
multiply-adds over whole contiguous arrays; the public (S, A, K) attributes are views.
"""

import numpy as np

from tinyrl._checks import ArgumentTypeError, check_gamma
from tinyrl.mdp.model import TabularMDP
from tinyrl.mdp.validation import (
    check_labels,
    check_probabilities,
    check_rewards,
    check_terminal,
    first_bad,
    slot_major,
)

__all__ = ["SparseMDP"]


class SparseMDP:
    """A finite MDP as successor lists: at most K successors per (s, a).

    Parameters
    ----------
    successors : array_like of int, shape (S, A, K)
        ``successors[s, a, k]`` is a next state, in ``[0, S)``. Duplicates are allowed; their
        probabilities add up. Unused slots get probability 0 (any valid index).
    probabilities : array_like of shape (S, A, K)
        ``probabilities[s, a, k] = P(successors[s, a, k] | s, a)``; sums over k to 1.
    rewards : array_like of shape (S, A) or (S, A, K)
        ``R(s, a)`` or the reward of each listed successor.
    terminal, discount, state_labels, action_labels
        As for :class:`TabularMDP`.

    Attributes
    ----------
    successors : ndarray of int64, shape (S, A, K)
    probabilities : ndarray of shape (S, A, K)
    rewards : ndarray of shape (S, A) or (S, A, K)
    expected_rewards : ndarray of shape (S, A)
        ``sum_k probabilities[s, a, k] * rewards[s, a, k]``.
    terminal : ndarray of shape (S,), bool
    n_states, n_actions, n_successors : int

    Examples
    --------
    >>> mdp = SparseMDP([[[1, 1]], [[1, 0]]], [[[0.5, 0.5]], [[1.0, 0.0]]], [[2.0], [0.0]],
    ...                 terminal=[False, True])
    >>> mdp.to_dense().transitions[0, 0].tolist()
    [0.0, 1.0]
    """

    def __init__(
        self,
        successors,
        probabilities,
        rewards,
        *,
        terminal=None,
        discount=1.0,
        state_labels=None,
        action_labels=None,
    ):
        succ = np.asarray(successors)
        if succ.ndim != 3 or 0 in succ.shape:
            raise ValueError(
                f"successors: expected shape (S, A, K) with S, A, K >= 1, got {succ.shape}"
            )
        if not np.issubdtype(succ.dtype, np.integer):
            raise ArgumentTypeError(
                f"successors: expected an integer array, got dtype {succ.dtype}"
            )
        S, A, K = succ.shape
        p = np.asarray(probabilities)
        if p.shape != succ.shape:
            raise ValueError(
                f"probabilities: expected shape {succ.shape} (as successors), got {p.shape}"
            )
        self.terminal = check_terminal(terminal, S)
        outside = ((succ < 0) | (succ >= S)).any(-1) & ~self.terminal[:, None]
        if outside.any():
            s, a = first_bad(outside)
            raise ValueError(
                f"successors: expected states in [0, {S}), got "
                f"{succ[s, a].tolist()} at (s, a) = ({s}, {a})"
            )
        # Own copies, stored slot-major (K, A, S): a sweep is then K gathers and multiply-adds
        # over whole contiguous arrays, and the max over actions runs along contiguous rows.
        # The public (S, A, K) attributes are transposed views of these copies.
        succ, p = slot_major(succ, np.int64), slot_major(p, np.float64)
        check_probabilities(p, self.terminal, "probabilities")
        R = check_rewards(rewards, [(S, A), (S, A, K)], as_slots=True)
        # Terminal states absorb with reward 0 (enforced, see the module docstring).
        t = self.terminal.nonzero()[0]
        succ[t] = t[:, None, None]
        p[t] = 0.0
        p[t, :, 0] = 1.0
        R[t] = 0.0
        self.successors, self.probabilities, self.rewards = succ, p, R
        self._scratch = None  # (A, S) work array of expected_next, made on first use
        self.discount = check_gamma(discount, "discount")
        self.n_states, self.n_actions, self.n_successors = S, A, K
        self.state_labels = check_labels(state_labels, S, "state_labels")
        self.action_labels = check_labels(action_labels, A, "action_labels")
        expected = R if R.ndim == 2 else (p * R).sum(-1)  # (S, A)
        self.expected_rewards = np.ascontiguousarray(expected.T).T  # (S, A), (A, S) in memory

    def __repr__(self):
        return (
            f"SparseMDP(n_states={self.n_states}, n_actions={self.n_actions}, "
            f"n_successors={self.n_successors}, terminal={int(self.terminal.sum())}, "
            f"discount={self.discount})"
        )

    def expected_next(self, V, policy=None):
        """``sum_k p_k V(s'_k)``, shape (S, A), or (S,) under ``policy``; see TabularMDP."""
        if policy is not None:
            s = np.arange(self.n_states)
            successors, p = self.successors[s, policy], self.probabilities[s, policy]  # (S, K)
            return np.einsum("sk,sk->s", p, V[successors])
        succ, p = self.successors.T, self.probabilities.T  # (K, A, S) views
        # mode="clip": the indices were checked at construction, and take() buffers `out`
        # (several times slower) under its default mode="raise"
        total = V.take(succ[0], mode="clip")  # (A, S)
        total *= p[0]
        if self._scratch is None:  # reused across calls (fresh pages cost ~20% of a sweep)
            self._scratch = np.empty_like(total)
        scratch = self._scratch  # never returned
        for k in range(1, self.n_successors):  # a few slots, each a whole-array step
            V.take(succ[k], out=scratch, mode="clip")
            scratch *= p[k]
            total += scratch
        return total.T  # (S, A)

    def q_values(self, V, gamma):
        """``Q(s,a) = R(s,a) + gamma sum_k p_k V(s'_k)``, shape (S, A); see TabularMDP."""
        Q = self.expected_next(V)
        Q *= gamma
        Q += self.expected_rewards
        return Q

    def policy_model(self, policy):
        """The Markov chain of a deterministic policy: ``P_pi`` (S, S) dense and ``r_pi`` (S,).

        Dense on purpose (exact policy evaluation solves with it); only for small S.
        """
        s = np.arange(self.n_states)
        P_pi = np.zeros((self.n_states, self.n_states))
        np.add.at(P_pi, (s[:, None], self.successors[s, policy]), self.probabilities[s, policy])
        return P_pi, self.expected_rewards[s, policy]

    def successors_within(self, mask, policy=None):
        """Whether every successor with positive probability lies in ``mask``; see TabularMDP."""
        succ, p = self.successors, self.probabilities
        if policy is not None:
            s = np.arange(self.n_states)
            succ, p = succ[s, policy], p[s, policy]  # (S, K)
        return ~((p > 0) & ~mask[succ]).any(-1)

    def to_dense(self):
        """The same MDP as a :class:`TabularMDP` (memory S * A * S floats)."""
        S, A, K = self.successors.shape
        # Flat index of (s, a, s') for every slot; bincount adds duplicates up.
        s, a = np.indices((S, A))  # (S, A) each
        flat = ((s * A + a)[..., None] * S + self.successors).ravel()  # (S * A * K,)
        p = self.probabilities.ravel()
        P = np.bincount(flat, weights=p, minlength=S * A * S).reshape(S, A, S)
        if self.rewards.ndim == 2:
            R = self.rewards
        else:
            # R(s,a,s2) = probability-weighted mean reward of the slots that lead to s2,
            # which keeps the expected reward sum_s2 P R unchanged.
            R = np.bincount(flat, weights=p * self.rewards.ravel(), minlength=S * A * S)
            R = R.reshape(S, A, S)
            np.divide(R, P, out=R, where=P > 0)  # sum p r / sum p = E[r | s, a, s2]
        return TabularMDP(
            P,
            R,
            terminal=self.terminal,
            discount=self.discount,
            state_labels=self.state_labels,
            action_labels=self.action_labels,
        )

    def to_sparse(self):
        """Return ``self`` (already sparse); lets code call ``to_sparse()`` on either form."""
        return self
