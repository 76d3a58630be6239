"""The lecture's 4x3 room against Russell & Norvig (AIMA ch. 17, Fig. 17.3 and 17.2(a)).

Living reward -0.04, gamma = 1, moves 0.8 / 0.1 / 0.1. Checked on the room built in this
test folder (conftest.py) and on tinyrl.envs' GridWorld, in dense and sparse form.
"""

import numpy as np
import pytest

from tinyrl.mdp import TabularMDP, policy_iteration, q_value_iteration, value_iteration

# R&N Fig. 17.3, (x, y) 1-based from the bottom left, published to 3 decimals
PUBLISHED_UTILITIES = {
    (1, 3): 0.812,
    (2, 3): 0.868,
    (3, 3): 0.918,
    (1, 2): 0.762,
    (3, 2): 0.660,
    (1, 1): 0.705,
    (2, 1): 0.655,
    (3, 1): 0.611,
    (4, 1): 0.388,
}
UP, RIGHT, DOWN, LEFT = range(4)
# R&N Fig. 17.2(a): the optimal policy for R = -0.04 (the long, safe way round)
PUBLISHED_POLICY = {
    (1, 3): RIGHT,
    (2, 3): RIGHT,
    (3, 3): RIGHT,
    (1, 2): UP,
    (3, 2): UP,
    (1, 1): UP,
    (2, 1): LEFT,
    (3, 1): LEFT,
    (4, 1): LEFT,
}


def gridworld_models(living_reward):
    """(model, state_of_xy) from tinyrl's GridWorld: dense and sparse."""
    envs = pytest.importorskip("tinyrl.envs")
    env = envs.make("GridWorld-v0", layout="4x3", living_reward=living_reward).unwrapped

    def state_of(xy):  # R&N (x, y) -> GridWorld (row, col), row 0 on top
        return env.state_of((3 - xy[1], xy[0] - 1))

    return [(env.mdp(), state_of), (env.mdp(sparse=True), state_of)]


@pytest.fixture
def models(room):
    own = room(-0.04)
    return [(own, own.state_labels.index)] + gridworld_models(-0.04)


@pytest.mark.parametrize("solver", [value_iteration, q_value_iteration, policy_iteration])
def test_utilities_and_policy_equal_the_published_ones(models, solver):
    for mdp, state_of in models:
        sol = solver(mdp) if solver is policy_iteration else solver(mdp, gamma=1.0, tol=1e-10)
        assert sol.converged, sol.message
        for xy, utility in PUBLISHED_UTILITIES.items():
            assert round(float(sol.V[state_of(xy)]), 3) == utility, xy
        for xy, action in PUBLISHED_POLICY.items():
            assert sol.policy[state_of(xy)] == action, xy
        assert sol.V[state_of((4, 3))] == 0.0 and sol.V[state_of((4, 2))] == 0.0


def test_gridworld_model_equals_the_independent_room(room):
    own = room(-0.04)
    for mdp, state_of in gridworld_models(-0.04):
        order = [state_of(xy) for xy in own.state_labels]  # our state i is GridWorld's order[i]
        dense = mdp.to_dense()
        assert np.allclose(dense.transitions[np.ix_(order, range(4), order)], own.transitions)
        assert np.allclose(dense.expected_rewards[order], own.expected_rewards)


def test_positive_living_reward_with_gamma_1_is_reported_as_diverging(room):
    for mdp in [room(0.01), room(0.01).to_sparse()]:
        for solver in (value_iteration, q_value_iteration):
            sol = solver(mdp, gamma=1.0)
            assert sol.diverged and not sol.converged
            assert "diverged" in sol.message and "+inf" in sol.message
            assert sol.iterations <= 64  # proved early, not by the budget
            assert (sol.V[~mdp.terminal] > 0.05).all()


def test_a_room_with_a_cost_per_step_and_no_way_out_diverges_downwards(room):
    mdp = room(-0.04)
    S = mdp.n_states
    sealed = TabularMDP(np.broadcast_to(np.eye(S)[:, None, :], (S, 4, S)), np.full((S, 4), -0.04))
    sol = value_iteration(sealed)
    assert sol.diverged and "-inf" in sol.message and sol.iterations <= 16


def test_discount_below_one_converges_for_a_positive_living_reward(room):
    sol = value_iteration(room(0.01), gamma=0.9, tol=1e-10)
    assert sol.converged and not sol.diverged
