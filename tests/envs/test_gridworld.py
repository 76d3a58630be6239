"""GridWorld: the lecture's 4x3 room and S&B's cliff, the exact model, sampling, maps, errors."""

import numpy as np
import pytest

from tinyrl.envs import GridWorld, ResetNeeded, make

EXIT = {"+": 1.0, "-": -1.0, "G": 0.0}
STEP = {0: (-1, 0), 1: (0, 1), 2: (1, 0), 3: (0, -1)}


def reference_model(env):
    """P (S, A, S) and expected rewards (S, A), written as plain loops over cells."""
    grid, S = env.layout, env.n_states
    P, expected = np.zeros((S, 4, S)), np.zeros((S, 4))
    side = (1 - env.success_prob) / 2
    for s in range(S):
        r, c = env.cell_of(s)
        if grid[r][c] in EXIT:
            P[s, :, s] = 1.0
            continue
        for a in range(4):
            for d, p in ((a, env.success_prob), ((a + 1) % 4, side), ((a - 1) % 4, side)):
                nr, nc = r + STEP[d][0], c + STEP[d][1]
                if not (0 <= nr < len(grid) and 0 <= nc < len(grid[0])) or grid[nr][nc] == "#":
                    nr, nc, reward = r, c, env.living_reward
                elif grid[nr][nc] == "C":
                    (nr, nc), reward = env.cell_of(env.start_state), env.cliff_reward
                else:
                    reward = env.living_reward + EXIT.get(grid[nr][nc], 0.0)
                P[s, a, env.state_of((nr, nc))] += p
                expected[s, a] += p * reward
    return P, expected


def value_iteration(P, R, sweeps=2000):
    V = np.zeros(P.shape[0])
    for _ in range(sweeps):
        V = np.einsum("sat,sat->sa", P, R + V).max(axis=1)
    return V


def test_room_is_the_lectures_4x3_world():
    env = make("GridWorld-v0", layout="4x3").unwrapped
    assert env.shape == (3, 4) and env.n_states == 11
    assert (env.living_reward, env.success_prob) == (-0.04, 0.8)
    # R&N's (x, y), 1-based from the bottom left, is (row, col) = (3 - y, x - 1) here
    assert env.cell_of(env.start_state) == (2, 0)  # (1, 1)
    assert env.grid.is_wall[1, 1] and env.state_index[1, 1] == -1  # wall at (2, 2)
    assert env.grid.exit_reward[0, 3] == 1.0 and env.grid.exit_reward[1, 3] == -1.0
    assert env.terminal.sum() == 2
    assert env.action_labels == ("up", "right", "down", "left")


@pytest.mark.parametrize(
    "kwargs",
    [
        dict(layout="4x3"),
        dict(layout="cliff"),
        dict(layout="cliff", success_prob=0.7),
        dict(layout=["S.#.", ".C.+", "..-G"], success_prob=0.6, living_reward=0.3),
    ],
)
def test_model_matches_the_slip_model_cell_by_cell(kwargs):
    env = GridWorld(**kwargs)
    P_ref, expected_ref = reference_model(env)
    dense = env.mdp()
    np.testing.assert_allclose(dense.transitions.sum(-1), 1.0, atol=1e-12)
    np.testing.assert_allclose(dense.transitions, P_ref, atol=1e-12)
    np.testing.assert_allclose(dense.expected_rewards, expected_ref, atol=1e-12)
    sparse = env.mdp(sparse=True)
    np.testing.assert_allclose(sparse.to_dense().transitions, P_ref, atol=1e-12)
    np.testing.assert_allclose(sparse.expected_rewards, expected_ref, atol=1e-12)
    assert np.array_equal(dense.terminal, env.terminal)
    assert dense.state_labels[env.start_state] == env.cell_of(env.start_state)


def test_room_from_the_start_moving_up():
    env = GridWorld(layout="4x3")
    P = env.mdp().transitions[env.start_state, 0]
    assert P[env.state_of((1, 0))] == pytest.approx(0.8)  # up
    assert P[env.state_of((2, 1))] == pytest.approx(0.1)  # slips right
    assert P[env.start_state] == pytest.approx(0.1)  # slips left into the border
    R = env.mdp().rewards
    assert R[env.state_of((0, 2)), 1, env.state_of((0, 3))] == pytest.approx(-0.04 + 1.0)


def test_values_are_russell_and_norvigs_utilities():
    mdp = GridWorld(layout="4x3").mdp()
    V = value_iteration(mdp.transitions, mdp.rewards)
    env = GridWorld(layout="4x3")
    published = {
        (0, 0): 0.812,
        (0, 1): 0.868,
        (0, 2): 0.918,
        (1, 0): 0.762,
        (1, 2): 0.660,
        (2, 0): 0.705,
        (2, 1): 0.655,
        (2, 2): 0.611,
        (2, 3): 0.388,
    }  # R&N Fig. 17.3
    for cell, u in published.items():
        assert V[env.state_of(cell)] == pytest.approx(u, abs=5e-4), cell


def test_cliff_is_sutton_and_bartos_example_6_6():
    env = GridWorld(layout="cliff")
    assert env.shape == (4, 12) and env.success_prob == 1.0 and env.n_states == 4 * 12 - 10
    mdp = env.mdp()
    V = value_iteration(mdp.transitions, mdp.rewards, sweeps=200)
    assert V[env.start_state] == pytest.approx(-13.0)  # up, 11 x right, down
    obs, _ = env.reset(seed=0)
    obs, reward, terminated, _, _ = env.step(1)  # right: into the cliff
    assert (obs, reward, terminated) == (env.start_state, -100.0, False)
    env.step(0)
    for _ in range(11):
        obs, reward, terminated, _, _ = env.step(1)
    obs, reward, terminated, _, _ = env.step(2)
    assert env.cell_of(obs) == (3, 11) and reward == -1.0 and terminated


def test_sampled_steps_agree_with_the_model():
    env = GridWorld(layout="4x3")
    P = env.mdp().transitions
    env.reset(seed=0)
    n = 2000
    for s in np.nonzero(~env.terminal)[0]:
        for a in range(4):
            counts = np.zeros(env.n_states)
            for _ in range(n):
                env.state, env._done = int(s), False
                counts[env.step(a)[0]] += 1
            sigma = np.sqrt(P[s, a] * (1 - P[s, a]) / n)
            assert np.all(np.abs(counts / n - P[s, a]) <= 5 * sigma + 1e-12), (s, a)


def test_same_seed_same_episode_different_seed_different():
    def episode(seed):
        env = make("GridWorld-v0", max_episode_steps=60)
        obs, _ = env.reset(seed=seed)
        trace, done = [obs], False
        while not done:
            obs, reward, terminated, truncated, _ = env.step(1)
            trace += [obs, reward]
            done = terminated or truncated
        return trace

    assert episode(3) == episode(3)
    assert len({tuple(episode(seed)) for seed in range(6)}) > 1


def test_malformed_maps_name_the_row_and_column():
    with pytest.raises(ValueError, match="row 1 has 3 characters, row 0 has 4"):
        GridWorld(layout=["S..+", "..."])
    with pytest.raises(ValueError, match="unknown character 'x' at row 1, column 2"):
        GridWorld(layout=["S..+", "..x."])
    with pytest.raises(ValueError, match="exactly one start 'S', found 0"):
        GridWorld(layout=["...+"])
    with pytest.raises(ValueError, match=r"found 2 at \(row, column\) \[\(0, 0\), \(0, 2\)\]"):
        GridWorld(layout=["S.S+"])
    with pytest.raises(
        ValueError,
        match=r"layout: expected a layout name \('4x3', 'cliff'\) "
        r"or a list of strings, got str 'room'",
    ):
        GridWorld(layout="room")
    with pytest.raises(ValueError, match=r"success_prob: expected a number in \[0, 1\], got 1.5"):
        GridWorld(success_prob=1.5)
    with pytest.raises(ValueError, match="exit_rewards: expected keys that are single characters"):
        GridWorld(layout=["S.+"], exit_rewards={"#": 1.0})
    assert GridWorld(layout=["S.T"], exit_rewards={"T": 10.0}).mdp().rewards[
        1, 1, 2
    ] == pytest.approx(9.96)


def test_slip_is_the_deprecated_name_of_success_prob_and_still_works():
    """slip= was the probability of *success*; the old name works one more release."""
    with pytest.warns(DeprecationWarning, match=r"slip= is deprecated, use success_prob="):
        old = GridWorld(layout="cliff", slip=0.7)
    assert old.success_prob == 0.7
    np.testing.assert_array_equal(
        old.mdp().transitions, GridWorld(layout="cliff", success_prob=0.7).mdp().transitions
    )
    with pytest.warns(DeprecationWarning, match="success_prob="):
        assert old.slip == 0.7
    with pytest.warns(DeprecationWarning, match="success_prob="):
        assert make("GridWorld-v0", slip=1.0).unwrapped.success_prob == 1.0
    with (
        pytest.warns(DeprecationWarning),
        pytest.raises(ValueError, match=r"slip: expected a number in \[0, 1\], got 2"),
    ):
        GridWorld(slip=2)  # the message names the argument that was written
    with pytest.raises(ValueError, match=r"slip: expected nothing when success_prob is given"):
        GridWorld(slip=0.8, success_prob=0.8)


def test_errors_on_bad_actions_cells_and_finished_episodes():
    env = GridWorld()
    with pytest.raises(ResetNeeded, match="reset"):
        env.step(0)
    env.reset(seed=0)
    with pytest.raises(
        ValueError,
        match=r"action: expected an action in the action space "
        r"Discrete\(4\), got 4",
    ):
        env.step(4)
    with pytest.raises(ValueError, match=r"cell \(1, 1\) is not a state"):
        env.state_of((1, 1))
    with pytest.raises(ValueError, match=r"state: expected an int in \[0, 10\], got 11"):
        env.cell_of(11)
    assert all(env.state_of(env.cell_of(s)) == s for s in range(env.n_states))
    env.state = env.state_of((0, 2))
    while not env.step(1)[2]:
        pass
    with pytest.raises(ResetNeeded, match="episode has ended"):
        env.step(1)
    with pytest.raises(ValueError, match="sparse=True"):
        GridWorld.open_grid(45).mdp()


def test_open_grid_sparse_model_is_the_dense_one():
    env = GridWorld.open_grid(6, 7, success_prob=0.8)
    assert env.shape == (6, 7) and env.cell_of(env.start_state) == (5, 0)
    np.testing.assert_allclose(env.mdp(sparse=True).to_dense().transitions, env.mdp().transitions)
    big = GridWorld.open_grid(200).mdp(sparse=True)
    assert big.successors.shape == (40_000, 4, 3) and big.state_labels is not None


def test_renders():
    env = GridWorld(layout="4x3", render_mode="ansi")
    env.reset(seed=0)
    assert env.render() == "...+\n.#.-\nA...\n"
    image = GridWorld(layout="4x3", render_mode="rgb_array")
    image.reset(seed=0)
    frame = image.render()
    assert frame.shape == (3 * 48, 4 * 48, 3) and frame.dtype == np.uint8
    assert tuple(frame[48 + 24, 48 + 24]) == (90, 90, 90)  # the wall
    assert tuple(frame[2 * 48 + 24, 24]) == (40, 80, 200)  # the agent at the start
