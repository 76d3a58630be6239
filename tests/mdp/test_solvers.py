"""Value iteration, Q-value iteration, policy evaluation and policy iteration on random MDPs."""

import numpy as np
import pytest

from tinyrl.mdp import (
    bellman_backup,
    greedy_policy,
    policy_evaluation,
    policy_iteration,
    q_value_iteration,
    random_mdp,
    value_iteration,
)


def random_cases(n=100):
    """n seeded random MDPs of varied size, density and discount, some episodic with gamma = 1."""
    rng = np.random.default_rng(2026)
    for seed in range(n):
        S, A = int(rng.integers(2, 25)), int(rng.integers(1, 5))
        episodic = seed % 4 == 0
        yield random_mdp(
            S,
            A,
            seed=seed,
            n_successors=None if episodic else int(rng.integers(1, S + 1)),
            n_terminal=1 if episodic else 0,
            discount=1.0 if episodic else float(rng.uniform(0.5, 0.95)),
        )


def test_value_and_policy_iteration_agree_on_100_random_mdps():
    tol = 1e-12
    for i, mdp in enumerate(random_cases()):
        vi, pi = value_iteration(mdp, tol=tol), policy_iteration(mdp)
        assert vi.converged and pi.converged, (i, vi.message, pi.message)
        gamma = mdp.discount
        # sup rule: |V_k - V*| <= tol gamma / (1 - gamma); episodic gamma = 1: a loose bound
        bound = tol * gamma / (1 - gamma) if gamma < 1 else 1e-9
        assert np.abs(vi.V - pi.V).max() <= bound, i
        assert np.array_equal(vi.policy, pi.policy), i


def test_exact_and_iterative_policy_evaluation_agree_within_1e_8():
    rng = np.random.default_rng(5)
    for seed in range(20):
        mdp = random_mdp(15, 3, seed=seed, n_successors=4, discount=0.9)
        policy = rng.integers(0, 3, size=15)
        exact = policy_evaluation(mdp, policy)
        iterative = policy_evaluation(mdp, policy, method="iterative", tol=1e-11)
        assert iterative.converged
        assert np.abs(exact.V - iterative.V).max() < 1e-8
        # V^pi satisfies its own Bellman equation
        assert np.allclose(bellman_backup(mdp, exact.V, policy=policy), exact.V, atol=1e-12)


def test_dense_and_sparse_forms_give_the_same_answers():
    for seed in range(10):
        dense = random_mdp(12, 3, seed=seed, n_successors=3, n_terminal=1, discount=0.95)
        sparse = dense.to_sparse()
        for solve in (value_iteration, q_value_iteration, policy_iteration):
            a, b = solve(dense), solve(sparse)
            assert np.allclose(a.V, b.V, atol=1e-12) and np.array_equal(a.policy, b.policy)
            assert a.iterations == b.iterations


def test_gauss_seidel_reaches_the_same_values_in_no_more_sweeps():
    mdp = random_mdp(20, 3, seed=1, n_successors=5, discount=0.9)
    sync, gs = value_iteration(mdp, tol=1e-11), value_iteration(mdp, tol=1e-11, in_place=True)
    assert gs.converged and np.abs(sync.V - gs.V).max() < 1e-9
    assert gs.iterations <= sync.iterations
    assert np.allclose(value_iteration(mdp.to_sparse(), tol=1e-11, in_place=True).V, gs.V)


def test_q_value_iteration_matches_value_iteration():
    mdp = random_mdp(10, 4, seed=2, discount=0.8)
    q, v = q_value_iteration(mdp, tol=1e-12), value_iteration(mdp, tol=1e-12)
    assert np.allclose(q.Q, v.Q, atol=1e-10) and np.array_equal(q.policy, v.policy)


def test_bellman_backup_equals_a_loop_and_the_policy_backup():
    mdp = random_mdp(5, 3, seed=7, discount=0.6)
    V = np.linspace(-1, 1, 5)
    loop = [
        max(mdp.expected_rewards[s, a] + 0.6 * mdp.transitions[s, a] @ V for a in range(3))
        for s in range(5)
    ]
    assert np.allclose(bellman_backup(mdp, V), loop)
    policy = np.array([0, 1, 2, 0, 1])
    loop_pi = [
        mdp.expected_rewards[s, policy[s]] + 0.6 * mdp.transitions[s, policy[s]] @ V
        for s in range(5)
    ]
    assert np.allclose(bellman_backup(mdp, V, policy=policy), loop_pi)


def test_residuals_record_each_sweep_and_shrink_by_gamma():
    mdp = random_mdp(8, 2, seed=0, discount=0.5)
    sol = value_iteration(mdp, tol=1e-9)
    assert len(sol.residuals) == sol.iterations and sol.residuals[-1] < 1e-9 <= sol.residuals[-2]
    assert (sol.residuals[1:] <= 0.5 * sol.residuals[:-1] + 1e-15).all()  # a gamma-contraction


def test_budget_exhausted_is_reported_not_hidden():
    sol = value_iteration(random_mdp(8, 2, seed=0, discount=0.99), max_iterations=5)
    assert not sol.converged and sol.iterations == 5 and "not converged" in sol.message


def test_greedy_policy_breaks_ties_towards_the_lowest_action():
    Q = np.array([[0.0, 1.0, 1.0], [2.0, 2.0 - 1e-12, 1.0], [-1.0, -1.0 + 1e-6, -5.0]])
    assert greedy_policy(Q).tolist() == [1, 0, 1]
    mdp = random_mdp(4, 2, seed=0)
    assert np.array_equal(greedy_policy(mdp, np.zeros(4)), greedy_policy(mdp.expected_rewards))


def test_undiscounted_values_of_a_policy_that_never_ends_are_refused():
    mdp = random_mdp(4, 1, seed=0, n_successors=1, discount=1.0)  # no terminal state
    with pytest.raises(ValueError, match="policy: with gamma = 1 its value is not finite"):
        policy_evaluation(mdp, np.zeros(4, dtype=int))


@pytest.mark.parametrize(
    "call, error, match",
    [
        (lambda m: value_iteration(m, tol=0), ValueError, "tol: expected a number > 0, got 0"),
        (lambda m: value_iteration(m, criterion="max"), ValueError, "criterion: expected one of"),
        (
            lambda m: value_iteration(m, gamma=2),
            ValueError,
            r"gamma: expected a number in \[0, 1\], got 2",
        ),
        (
            lambda m: value_iteration("mdp"),
            TypeError,
            "mdp: expected a TabularMDP or SparseMDP, got str",
        ),
        (
            lambda m: value_iteration(m, V0=np.zeros(3)),
            ValueError,
            r"V0: expected an array of shape \(4,\), got shape \(3,\)",
        ),
        (
            lambda m: policy_evaluation(m, [0, 1, 2, 0]),
            ValueError,
            "policy: expected actions in \\[0, 2\\), got 2 at state 2",
        ),
        (
            lambda m: policy_evaluation(m, np.zeros(4, dtype=int), method="lu"),
            ValueError,
            "method: expected one of",
        ),
        (
            lambda m: bellman_backup(m, np.zeros(5)),
            ValueError,
            r"V: expected an array of shape \(4,\)",
        ),
    ],
)
def test_solver_errors_name_the_argument(call, error, match):
    with pytest.raises(error, match=match):
        call(random_mdp(4, 2, seed=0))


def test_span_rule_matches_pymdptoolbox_value_iteration():
    mdptoolbox = pytest.importorskip(
        "mdptoolbox.mdp", reason='pymdptoolbox: a reference, in the ci extra (pip install ".[ci]")'
    )
    for seed in range(5):
        mdp = random_mdp(30, 3, seed=seed, n_successors=5, discount=0.9)
        ref = mdptoolbox.ValueIteration(
            mdp.transitions.transpose(1, 0, 2), mdp.expected_rewards, 0.9, epsilon=0.01
        )
        ref.run()
        ours = value_iteration(mdp, tol=0.01 * (1 - 0.9) / 0.9, criterion="span")
        assert ours.iterations == ref.iter
        assert np.allclose(ours.V, ref.V, atol=1e-12)
        assert ours.policy.tolist() == list(ref.policy)


def test_terminal_values_are_zero_whatever_the_input_holds_there():
    mdp = random_mdp(6, 2, seed=9, n_terminal=2, discount=1.0)
    V = np.full(6, 5.0)
    out = bellman_backup(mdp, V)
    assert (out[mdp.terminal] == 0).all()
    assert np.allclose(out, bellman_backup(mdp, np.where(mdp.terminal, 0.0, V)))
    sol = value_iteration(mdp, V0=np.full(6, 100.0), tol=1e-12)
    assert np.allclose(sol.V, value_iteration(mdp, tol=1e-12).V, atol=1e-9)
