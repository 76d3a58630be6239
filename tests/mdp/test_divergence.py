"""The closed-subset search against brute-force reachability, and the divergence proof."""

import numpy as np
import pytest

from tinyrl.mdp import TabularMDP, policy_evaluation, random_mdp, value_iteration
from tinyrl.mdp.divergence import closed_subset, never_terminating, unbounded_states


def reaches_terminal(mdp, policy):
    """For each state: can the policy reach a terminal state? (breadth-first, by loops)"""
    P = mdp.transitions[np.arange(mdp.n_states), policy]  # (S, S)
    reach = set(np.flatnonzero(mdp.terminal).tolist())
    grew = True
    while grew:
        grew = False
        for s in range(mdp.n_states):
            if s not in reach and any(P[s, t] > 0 for t in reach):
                reach.add(s)
                grew = True
    return np.array([s in reach for s in range(mdp.n_states)])


def test_never_terminating_is_the_set_that_cannot_reach_a_terminal():
    rng = np.random.default_rng(0)
    for seed in range(30):
        mdp = random_mdp(10, 2, seed=seed, n_successors=2, n_terminal=2, discount=1.0)
        policy = rng.integers(0, 2, size=10)
        expected = ~reaches_terminal(mdp, policy)
        for model in (mdp, mdp.to_sparse()):
            assert np.array_equal(never_terminating(model, policy), expected), seed


def test_closed_subset_under_every_action_and_its_round_limit():
    # a chain 0 -> 1 -> 2 -> 3 -> 3, action 1 stays put
    S = 4
    P = np.zeros((S, 2, S))
    P[np.arange(S), 0, np.minimum(np.arange(S) + 1, S - 1)] = 1.0
    P[np.arange(S), 1, np.arange(S)] = 1.0
    mdp = TabularMDP(P, np.zeros((S, 2)))
    everything = np.ones(S, dtype=bool)
    assert closed_subset(mdp, everything).all()
    assert closed_subset(mdp, np.arange(S) < 3).tolist() == [False] * 4  # peels 2, 1, 0
    assert closed_subset(mdp, np.arange(S) < 3, max_rounds=2) is None  # not settled yet
    assert closed_subset(mdp, np.arange(S) < 3, policy=np.ones(S, dtype=int)).tolist() == [
        True,
        True,
        True,
        False,
    ]


def test_the_proof_and_the_evaluation_refusal_agree_on_a_room_that_pays_to_stay(room):
    mdp = room(0.01)
    sol = value_iteration(mdp, gamma=1.0)
    up, down = unbounded_states(mdp, sol.V, threshold=1e-8)
    assert sol.diverged and up.any() and not down.any()
    assert np.array_equal(up, never_terminating(mdp, sol.policy) & up)
    with pytest.raises(ValueError, match="never reaches a terminal state"):
        policy_evaluation(mdp, sol.policy)
