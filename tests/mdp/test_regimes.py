"""The policy phase diagram of the 4x3 room against an independent brute-force sweep."""

import numpy as np
import pytest

from tinyrl.mdp import TabularMDP, policy_evaluation, policy_regimes, random_mdp, value_iteration

UP, RIGHT, DOWN, LEFT = range(4)


def brute_force_policies(room, rewards, sweeps=3000):
    """Optimal policies for many living rewards at once: plain value iteration written here,
    vectorised over the rewards, gamma = 1, ties to the lowest action within 1e-9."""
    base = room(0.0)
    P, X, live = base.transitions, base.expected_rewards, ~base.terminal  # (S,A,S), (S,A)
    R = X[None] + rewards[:, None, None] * live[None, :, None]  # (n, S, A)
    V = np.zeros((len(rewards), base.n_states))
    for _ in range(sweeps):
        Q = R + np.einsum("sat,nt->nsa", P, V)
        V_new = Q.max(-1)
        if np.abs(V_new - V).max() < 1e-13:
            break
        V = V_new
    assert np.abs(V_new - V).max() < 1e-13, "brute force did not converge"
    return np.argmax(Q >= Q.max(-1, keepdims=True) - 1e-9, axis=-1)  # (n, S)


@pytest.fixture(scope="module")
def room_regimes(room):
    return room, policy_regimes(room, -3.0, 0.5, xtol=1e-7)


def test_change_points_agree_with_a_brute_force_sweep(room_regimes):
    room, regimes = room_regimes
    rewards = np.linspace(-3.0, -0.002, 3000)  # spacing 1e-3
    policies = brute_force_policies(room, rewards)
    changed = np.flatnonzero((policies[1:] != policies[:-1]).any(-1))
    brute = [(rewards[i], rewards[i + 1]) for i in changed]  # brackets of each change
    found = [r.high for r in regimes[:-1]]  # change points, ascending
    inside = [c for c in found if c < -0.002]
    assert len(inside) == len(brute), (inside, brute)
    for c, (a, b) in zip(inside, brute):
        assert a - 1e-7 <= c <= b + 1e-7
    # and the policy of every regime is the brute force's in its interior
    for reg in regimes:
        mid = np.flatnonzero((rewards > reg.low + 1e-6) & (rewards < reg.high - 1e-6))
        for i in mid[:: max(1, len(mid) // 5)]:
            assert np.array_equal(policies[i][~room(0.0).terminal], reg.policy[~room(0.0).terminal])


def test_the_lectures_four_regimes(room_regimes):
    room, regimes = room_regimes
    cells = room(0.0).state_labels
    s = cells.index

    def regime_at(r):
        return next(reg for reg in regimes if reg.low <= r <= reg.high)

    def enters_minus_one(r):
        """For each state: probability that the regime's policy steps into the -1 exit."""
        mdp = room(r)
        pi = regime_at(r).policy
        return mdp.transitions[np.arange(mdp.n_states), pi, s((4, 2))]

    # -2: dash for the nearest exit, even the -1 (next to it, walk straight in)
    assert regime_at(-2.0).policy[s((3, 2))] == RIGHT and enters_minus_one(-2.0)[s((3, 2))] == 0.8
    # -0.04: the long safe way round, R&N Fig. 17.2(a)
    assert regime_at(-0.04).policy[s((3, 1))] == LEFT and regime_at(-0.04).policy[s((3, 2))] == UP
    # slightly negative: avoid the -1 at any cost (no state ever risks stepping into it)
    assert enters_minus_one(-0.01)[~room(0.0).terminal].max() == 0.0
    # positive: never leave; with gamma = 1 the values diverge and this is reported
    positive = regime_at(0.01)
    assert positive.diverged and positive.low == pytest.approx(0.0, abs=1e-6)
    assert positive.high == 0.5 and not any(r.diverged for r in regimes[:-1])


def test_the_change_points_are_where_two_policies_have_equal_value(room_regimes):
    room, regimes = room_regimes
    for left, right in zip(regimes[:-2], regimes[1:-1]):  # finite-valued neighbours
        c = left.high
        mdp = room(c)
        v_left, v_right = (policy_evaluation(mdp, reg.policy).V for reg in (left, right))
        assert np.abs(v_left - v_right).max() < 1e-5, c


def test_regimes_on_a_parameter_of_a_random_mdp_and_errors():
    base = random_mdp(5, 2, seed=3, discount=0.9)

    def mdp_for(x):
        return TabularMDP(base.transitions, base.expected_rewards + [0.0, x], discount=0.9)

    regimes = policy_regimes(mdp_for, -5.0, 5.0, n_grid=9)
    assert [r.low for r in regimes[1:]] == [r.high for r in regimes[:-1]]
    assert regimes[0].low == -5.0 and regimes[-1].high == 5.0
    for reg in regimes:  # each regime's policy is optimal in its middle
        assert np.array_equal(
            value_iteration(mdp_for((reg.low + reg.high) / 2), tol=1e-12).policy, reg.policy
        )
    with pytest.raises(ValueError, match="low, high: expected low < high"):
        policy_regimes(mdp_for, 1.0, 1.0)
    with pytest.raises(ValueError, match="n_grid: expected an int >= 2, got 1"):
        policy_regimes(mdp_for, 0.0, 1.0, n_grid=1)


def test_a_solver_that_does_not_settle_is_an_error_not_a_regime():
    def budget_solver(mdp):
        return value_iteration(mdp, max_iterations=2)

    with pytest.raises(
        RuntimeError, match="policy_regimes: no solution at parameter .*not converged"
    ):
        policy_regimes(
            lambda x: random_mdp(4, 2, seed=0, discount=0.9), 0.0, 1.0, solve=budget_solver
        )
