"""Bad arguments to the MDP models and solvers: refused with the checker's message.

Each case here was accepted (or failed with a message that did not name the argument)
before the solvers validated their arguments through ``tinyrl._checks``.
"""

import numpy as np
import pytest

from tinyrl._checks import ArgumentTypeError
from tinyrl.mdp import (
    SparseMDP,
    TabularMDP,
    bellman_backup,
    greedy_policy,
    policy_evaluation,
    policy_iteration,
    policy_regimes,
    q_value_iteration,
    random_mdp,
    value_iteration,
)

SOLVERS = [
    lambda m, **kw: value_iteration(m, **kw),
    lambda m, **kw: q_value_iteration(m, **kw),
    lambda m, **kw: policy_iteration(m, **kw),
    lambda m, **kw: policy_evaluation(m, np.zeros(4, dtype=int), **kw),
    lambda m, **kw: bellman_backup(m, np.zeros(4), **kw),
    lambda m, **kw: greedy_policy(m, np.zeros(4), **kw),
]


@pytest.mark.parametrize("solve", SOLVERS)
@pytest.mark.parametrize(
    "gamma, shown", [("0.9", "str '0.9'"), (True, "bool True"), ([0.9], r"list \[0.9\]")]
)
def test_gamma_of_the_wrong_type_is_refused_by_every_solver(solve, gamma, shown):
    with pytest.raises(
        ArgumentTypeError, match=rf"gamma: expected a number in \[0, 1\], got {shown}"
    ):
        solve(random_mdp(4, 2, seed=0), gamma=gamma)


@pytest.mark.parametrize("solve", SOLVERS)
def test_gamma_out_of_range_is_the_same_message_everywhere(solve):
    with pytest.raises(ValueError, match=r"^gamma: expected a number in \[0, 1\], got 1.5$"):
        solve(random_mdp(4, 2, seed=0), gamma=1.5)


@pytest.mark.parametrize(
    "discount, error, shown",
    [
        ("0.9", ArgumentTypeError, "str '0.9'"),
        (True, ArgumentTypeError, "bool True"),
        (float("nan"), ValueError, "nan"),
    ],
)
def test_model_discount_is_checked_like_gamma(discount, error, shown):
    P = np.ones((2, 1, 2)) / 2
    with pytest.raises(error, match=rf"discount: expected a number in \[0, 1\], got {shown}"):
        TabularMDP(P, np.zeros((2, 1)), discount=discount)
    with pytest.raises(error, match=rf"discount: expected a number in \[0, 1\], got {shown}"):
        SparseMDP(
            np.zeros((2, 1, 1), dtype=int), np.ones((2, 1, 1)), np.zeros((2, 1)), discount=discount
        )
    with pytest.raises(error, match="discount: expected"):
        random_mdp(2, 1, seed=0, discount=discount)


@pytest.mark.parametrize(
    "call, error, match",
    [
        # True is not an iteration count
        (
            lambda m: value_iteration(m, max_iterations=True),
            ArgumentTypeError,
            "max_iterations: expected an int >= 1, got bool True",
        ),
        # the iterative evaluation with no sweep at all crashed with UnboundLocalError
        (
            lambda m: policy_evaluation(
                m, np.zeros(4, dtype=int), method="iterative", max_iterations=0
            ),
            ValueError,
            "max_iterations: expected an int >= 1, got 0",
        ),
        (
            lambda m: policy_evaluation(m, np.zeros(4, dtype=int), method="iterative", tol="1e-3"),
            ArgumentTypeError,
            "tol: expected a number > 0, got str '1e-3'",
        ),
        (
            lambda m: policy_iteration(m, max_iterations=2.5),
            ArgumentTypeError,
            "max_iterations: expected an int >= 1, got float 2.5",
        ),
        (
            lambda m: policy_iteration(m, evaluation="lu"),
            ValueError,
            "evaluation: expected one of 'exact', 'iterative', got str 'lu'",
        ),
        # a NaN start value made every value NaN
        (
            lambda m: value_iteration(m, V0=[0.0, np.nan, 0.0, 0.0]),
            ValueError,
            "V0: expected finite values, got nan at index 1",
        ),
        (
            lambda m: greedy_policy(np.array([[0.0, np.nan]])),
            ValueError,
            r"mdp_or_Q: expected finite values, got nan at index \(0, 1\)",
        ),
        (
            lambda m: greedy_policy(m.expected_rewards, tie_tolerance=-1.0),
            ValueError,
            "tie_tolerance: expected a number >= 0, got -1.0",
        ),
    ],
)
def test_solver_arguments(call, error, match):
    with pytest.raises(error, match=match):
        call(random_mdp(4, 2, seed=0))


def test_random_mdp_counts_are_ints():
    # 1.5 terminal states made the last two states terminal without a word
    with pytest.raises(ArgumentTypeError, match="n_terminal: expected an int in"):
        random_mdp(4, 2, seed=0, n_terminal=1.5)
    with pytest.raises(ArgumentTypeError, match="n_states: expected an int >= 1, got bool True"):
        random_mdp(True, 2, seed=0)
    with pytest.raises(ValueError, match="reward_scale: expected a number >= 0, got -1.0"):
        random_mdp(4, 2, seed=0, reward_scale=-1.0)


def test_policy_regimes_bounds_are_numbers():
    with pytest.raises(ArgumentTypeError, match="low: expected a finite number, got str 'a'"):
        policy_regimes(lambda x: random_mdp(4, 2, seed=0), "a", 1.0)


def test_model_arrays_name_what_is_wrong():
    P = np.ones((2, 1, 2)) / 2
    P[1, 0, 0] = np.nan
    with pytest.raises(
        ValueError,
        match=r"transitions: expected finite probabilities, got nan at "
        r"\(s, a\) = \(1, 0\)",
    ):
        TabularMDP(P, np.zeros((2, 1)))
    with pytest.raises(ArgumentTypeError, match="successors: expected an integer array"):
        SparseMDP([[[0.0]], [[1.0]]], [[[1.0]], [[1.0]]], np.zeros((2, 1)))
