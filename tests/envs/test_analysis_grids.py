"""The CS188 analysis grids: their maps, the planned path, and exact values in closed form."""

import numpy as np
import pytest

from tinyrl.envs.analysis_grids import (
    ANALYSIS_GRIDS,
    analysis_grid,
    follow_policy,
    optimal_path,
    solve_grid,
)

UP, RIGHT, DOWN, LEFT = range(4)


def test_the_maps_have_their_exits_and_a_start():
    discount = analysis_grid("discount")
    assert discount.shape == (5, 5) and discount.grid.start == (3, 0)
    assert int(discount.terminal.sum()) == 2 + 5  # +1, +10 and five cliff cells
    bridge = analysis_grid("bridge")
    assert bridge.shape == (3, 7) and int(bridge.terminal.sum()) == 2 + 10
    assert set(ANALYSIS_GRIDS) == {"discount", "bridge"}


def test_noise_is_one_minus_the_probability_of_the_intended_move():
    assert analysis_grid("discount", noise=0.2).success_prob == pytest.approx(0.8)
    assert analysis_grid("discount", noise=0.0).success_prob == 1.0


def test_follow_policy_stops_at_an_exit_or_at_a_repeated_cell():
    world = analysis_grid("discount")
    down = follow_policy(world, np.full(world.n_states, DOWN))
    assert down.cells == ((3, 0), (4, 0)) and down.exit == "x"
    up = follow_policy(world, np.full(world.n_states, UP))  # up the left column, then bumps
    assert up.cells == ((3, 0), (2, 0), (1, 0), (0, 0)) and up.exit is None
    right = follow_policy(world, np.full(world.n_states, RIGHT))  # along the cliff, bumps
    assert right.exit is None and right.beside("x") and not up.beside("x")


def test_optimal_values_match_the_closed_form_without_noise():
    # No noise: the short way along the cliff to the +10 takes 5 moves, the reward comes on
    # entering the exit, so V*(start) = 10 gamma^4 (living reward 0).
    world, solution = solve_grid("discount", living_reward=0.0, discount=0.9, noise=0.0)
    start = world.state_of(world.grid.start)
    assert solution.V[start] == pytest.approx(10 * 0.9**4)
    path = optimal_path("discount", living_reward=0.0, discount=0.9, noise=0.0)
    assert path.exit == "d" and path.beside("x") and len(path.cells) == 6
    # A living reward r per move adds r (1 + gamma + gamma^2) on the 3-move way to the +1,
    # which wins at gamma = 0.3: 0.09 + r (1.39) against 10 * 0.3^4 + r (1 + ... + 0.3^4).
    world, solution = solve_grid("discount", living_reward=-1.0, discount=0.3, noise=0.0)
    assert solution.V[start] == pytest.approx(-1.0 * (1 + 0.3 + 0.09) + 1.0 * 0.09)
    assert optimal_path("discount", living_reward=-1.0, discount=0.3, noise=0.0).exit == "n"


def test_the_bridge_is_crossed_only_without_noise():
    assert optimal_path("bridge", living_reward=0.0, discount=0.9, noise=0.0).exit == "d"
    assert optimal_path("bridge", living_reward=0.0, discount=0.9, noise=0.2).exit == "n"


def test_noise_sends_the_agent_round_by_the_top():
    path = optimal_path("discount", living_reward=0.0, discount=0.9, noise=0.2)
    assert path.exit == "d" and not path.beside("x") and (0, 2) in path.cells


def test_diverging_values_mean_the_agent_never_leaves():
    _, solution = solve_grid("discount", living_reward=1.0, discount=1.0, noise=0.2)
    assert solution.diverged
    path = optimal_path("discount", living_reward=1.0, discount=1.0, noise=0.2)
    assert path.cells == ((3, 0),) and path.exit is None


def test_bad_arguments_name_themselves():
    with pytest.raises(ValueError, match="name: expected one of"):
        analysis_grid("Discount")
    with pytest.raises(ValueError, match="noise: expected"):
        analysis_grid("bridge", noise=1.5)
    with pytest.raises(ValueError, match="discount: expected"):
        optimal_path("bridge", living_reward=0.0, discount=1.2, noise=0.0)
    with pytest.raises(ValueError, match="living_reward: expected"):
        optimal_path("bridge", living_reward=float("nan"), discount=0.9, noise=0.0)
