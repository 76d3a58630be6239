"""TabularMDP / SparseMDP: validation, absorbing terminals, dense <-> sparse, random_mdp."""

import numpy as np
import pytest

from tinyrl.mdp import SparseMDP, TabularMDP, random_mdp


def chain(n=3):
    """0 -> 1 -> ... -> n-1 (terminal) with one action, reward -1 per step."""
    P = np.zeros((n, 1, n))
    P[np.arange(n - 1), 0, np.arange(1, n)] = 1.0
    return P, -np.ones((n, 1)), np.arange(n) == n - 1


def test_dense_rejects_rows_that_do_not_sum_to_one_and_names_s_a():
    P, R, _ = chain()
    P[1, 0, 0] = 0.5
    with pytest.raises(
        ValueError, match=r"transitions: expected each row to sum to 1.*1\.5.*\(1, 0\)"
    ):
        TabularMDP(P, R)


def test_dense_rejects_negative_probabilities_and_names_s_a():
    P, R, _ = chain()
    P[0, 0, 2], P[0, 0, 0] = -0.5, 0.5
    with pytest.raises(ValueError, match=r"non-negative.*\(0, 0\)"):
        TabularMDP(P, R)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (
            dict(transitions=np.ones((2, 1, 3)) / 3, rewards=np.zeros((2, 1))),
            r"transitions: expected shape \(S, A, S\)",
        ),
        (
            dict(transitions=np.ones((2, 1, 2)) / 2, rewards=np.zeros((2, 2))),
            r"rewards: expected shape \(2, 1\) or \(2, 1, 2\), got \(2, 2\)",
        ),
        (
            dict(transitions=np.ones((2, 1, 2)) / 2, rewards=np.zeros((2, 1)), discount=1.5),
            r"discount: expected a number in \[0, 1\], got 1.5",
        ),
        (
            dict(transitions=np.ones((2, 1, 2)) / 2, rewards=np.zeros((2, 1)), terminal=[0, 1]),
            r"terminal: expected a bool array of shape \(2,\)",
        ),
        (
            dict(
                transitions=np.ones((2, 1, 2)) / 2,
                rewards=np.zeros((2, 1)),
                action_labels=["a", "b"],
            ),
            r"action_labels: expected 1 labels, got 2",
        ),
    ],
)
def test_dense_shape_errors(kwargs, match):
    with pytest.raises(ValueError, match=match):
        TabularMDP(kwargs.pop("transitions"), kwargs.pop("rewards"), **kwargs)


def test_sparse_errors_name_the_argument_and_s_a():
    with pytest.raises(
        ValueError,
        match=r"successors: expected states in \[0, 2\), got \[0, 5\] at \(s, a\) = \(1, 0\)",
    ):
        SparseMDP([[[0, 1]], [[0, 5]]], [[[0.5, 0.5]], [[0.5, 0.5]]], np.zeros((2, 1)))
    with pytest.raises(ValueError, match=r"probabilities: expected each row to sum to 1.*\(0, 0\)"):
        SparseMDP([[[0, 1]], [[0, 1]]], [[[0.5, 0.6]], [[0.5, 0.5]]], np.zeros((2, 1)))
    with pytest.raises(ValueError, match=r"probabilities: expected shape \(2, 1, 2\)"):
        SparseMDP([[[0, 1]], [[0, 1]]], [[[1.0]], [[1.0]]], np.zeros((2, 1)))
    with pytest.raises(TypeError, match="successors: expected an integer array"):
        SparseMDP([[[0.0]], [[1.0]]], [[[1.0]], [[1.0]]], np.zeros((2, 1)))


def test_terminal_rows_are_made_absorbing_with_zero_reward_and_inputs_are_not_modified():
    P, R, terminal = chain()
    P[2] = 0.0  # terminal rows may be left empty
    R[2] = 5.0
    P_before, R_before = P.copy(), R.copy()
    mdp = TabularMDP(P, R, terminal=terminal)
    assert mdp.transitions[2, 0].tolist() == [0.0, 0.0, 1.0]
    assert mdp.expected_rewards[2, 0] == 0.0
    assert np.array_equal(P, P_before) and np.array_equal(R, R_before)
    sparse = SparseMDP(
        np.zeros((3, 1, 2), dtype=int), np.full((3, 1, 2), 0.5), R, terminal=terminal
    )
    assert sparse.successors[2, 0, 0] == 2 and sparse.probabilities[2, 0].tolist() == [1.0, 0.0]
    assert sparse.expected_rewards[2, 0] == 0.0


def test_expected_rewards_from_rewards_of_shape_s_a_s():
    P = np.array([[[0.25, 0.75]], [[0.0, 1.0]]])
    R = np.array([[[4.0, 8.0]], [[0.0, 0.0]]])
    assert TabularMDP(P, R).expected_rewards[0, 0] == pytest.approx(0.25 * 4 + 0.75 * 8)


def test_sparse_duplicates_add_up_and_keep_the_expected_reward():
    succ = [[[1, 1, 0]], [[1, 1, 1]]]
    p = [[[0.3, 0.5, 0.2]], [[1.0, 0.0, 0.0]]]
    r = [[[1.0, 3.0, -1.0]], [[0.0, 0.0, 0.0]]]
    sparse = SparseMDP(succ, p, r, terminal=[False, True])
    dense = sparse.to_dense()
    assert dense.transitions[0, 0].tolist() == pytest.approx([0.2, 0.8])
    assert dense.expected_rewards[0, 0] == pytest.approx(0.3 * 1 + 0.5 * 3 - 0.2)
    assert sparse.expected_rewards[0, 0] == pytest.approx(dense.expected_rewards[0, 0])


@pytest.mark.parametrize("n_successors", [1, 3, None])
def test_dense_sparse_round_trip_and_same_backups(n_successors):
    dense = random_mdp(9, 3, seed=4, n_successors=n_successors, n_terminal=2)
    sparse = dense.to_sparse()
    back = sparse.to_dense()
    assert np.allclose(back.transitions, dense.transitions)
    assert np.allclose(back.expected_rewards, dense.expected_rewards)
    assert np.array_equal(sparse.terminal, dense.terminal)
    V = np.random.default_rng(0).normal(size=9)
    policy = np.random.default_rng(1).integers(0, 3, size=9)
    assert np.allclose(sparse.q_values(V, 0.7), dense.q_values(V, 0.7))
    assert np.allclose(sparse.expected_next(V, policy), dense.expected_next(V, policy))
    assert np.allclose(sparse.policy_model(policy)[0], dense.policy_model(policy)[0])


def test_q_values_equal_a_loop_over_states_actions_and_successors():
    mdp = random_mdp(6, 2, seed=3)
    V = np.arange(6.0)
    loop = np.array(
        [
            [
                mdp.expected_rewards[s, a]
                + 0.9 * sum(mdp.transitions[s, a, t] * V[t] for t in range(6))
                for a in range(2)
            ]
            for s in range(6)
        ]
    )
    assert np.allclose(mdp.q_values(V, 0.9), loop)


def test_random_mdp_is_seeded_and_valid():
    a, b = random_mdp(7, 2, seed=11, n_successors=3), random_mdp(7, 2, seed=11, n_successors=3)
    assert np.array_equal(a.transitions, b.transitions)
    assert not np.array_equal(a.transitions, random_mdp(7, 2, seed=12, n_successors=3).transitions)
    assert ((a.transitions > 0).sum(-1) <= 3).all()
    assert random_mdp(7, 2, seed=0, n_terminal=2).terminal.tolist() == [False] * 5 + [True] * 2
    with pytest.raises(ValueError, match=r"n_successors: expected an int in \[1, 7\], got 9"):
        random_mdp(7, 2, seed=0, n_successors=9)
