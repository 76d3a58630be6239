"""Pong and VectorPong: seeded determinism, one game two ways, the frame, the talk's point."""

import numpy as np
import pytest

from tinyrl.envs import (
    AutoresetMode,
    FrameDifference,
    Pong,
    ResetNeeded,
    SyncVectorEnv,
    VectorPong,
    check_env,
    make,
)


def _play(env, seed, actions):
    obs, _ = env.reset(seed=seed)
    out = [obs]
    for a in actions:
        obs, r, terminated, truncated, info = env.step(int(a))
        out.append((obs, r, terminated))
        if terminated:
            break
    return out


def test_same_seed_same_game_bit_for_bit_and_another_seed_differs():
    actions = np.random.default_rng(0).integers(3, size=400)
    a, b = (
        _play(Pong(frame_shape=(40, 40)), 3, actions),
        _play(Pong(frame_shape=(40, 40)), 3, actions),
    )
    assert all(np.array_equal(x[0], y[0]) and x[1:] == y[1:] for x, y in zip(a[1:], b[1:]))
    c = _play(Pong(frame_shape=(40, 40)), 4, actions)
    assert any(not np.array_equal(x[0], y[0]) for x, y in zip(a[1:], c[1:]))


def test_frame_size_draws_the_same_game():
    actions = np.random.default_rng(1).integers(3, size=600)
    small, large = _play(Pong(frame_shape=(40, 40)), 7, actions), _play(Pong(), 7, actions)
    assert [s[1] for s in small[1:]] == [s[1] for s in large[1:]]  # same points, same steps
    assert small[0].shape == (40, 40) and large[0].shape == (80, 80)
    assert set(np.unique(large[0])) == {0.0, 1.0}
    # the agent's paddle is drawn in the right columns, the opponent's in the left
    assert large[0][:, 76:78].sum() == 16 * 2 and large[0][:, 2:4].sum() == 16 * 2


def test_check_env_both_sizes_and_errors():
    check_env(Pong(frame_shape=(40, 40)))
    env = make("Pong-v0")
    assert env.spec.max_episode_steps == 20_000 and env.observation_space.shape == (80, 80)
    with pytest.raises(ValueError, match="action"):
        env.reset(seed=0) and env.step(3)
    with pytest.raises(ValueError, match="action"):
        env.step(-1)
    with pytest.raises(ValueError, match=r"frame_shape\[0\]: expected"):
        Pong(frame_shape=(8, 40))
    with pytest.raises(ValueError, match="frame_shape: expected a pair"):
        Pong(frame_shape=40)
    with pytest.raises(ResetNeeded):
        Pong().step(0)
    frame = Pong(render_mode="rgb_array", frame_shape=(40, 40))
    frame.reset(seed=0)
    assert frame.render().shape == (160, 160, 3) and frame.render().dtype == np.uint8


def test_a_game_ends_at_points_to_win_with_the_score_in_info():
    env = Pong(frame_shape=(40, 40), points_to_win=3)
    env.reset(seed=0)
    total, terminated = 0.0, False
    while not terminated:
        _, r, terminated, _, info = env.step(1)
        total += r
    assert max(info["score"]) == 3 and total == info["score"][0] - info["score"][1]
    with pytest.raises(ResetNeeded):
        env.step(1)


@pytest.mark.parametrize("frame_difference", [False, True])
def test_vector_pong_equals_single_pong_game_by_game(frame_difference):
    n, steps = 4, 400
    wrap = FrameDifference if frame_difference else (lambda e: e)
    single = SyncVectorEnv(
        [lambda: wrap(Pong(frame_shape=(40, 40), points_to_win=1)) for _ in range(n)],
        autoreset_mode=AutoresetMode.SAME_STEP,
    )
    vector = VectorPong(n, frame_shape=(40, 40), points_to_win=1, frame_difference=frame_difference)
    a, _ = single.reset(seed=10)
    b, _ = vector.reset(seed=10)
    assert np.array_equal(a, b)
    rng, ends = np.random.default_rng(0), 0
    for t in range(steps):
        actions = rng.integers(3, size=n)
        x, y = single.step(actions), vector.step(actions)
        for name, u, v in zip(("obs", "reward", "terminated"), x[:3], y[:3]):
            assert np.array_equal(u, v), f"step {t}: {name} differs"
        for i in np.flatnonzero(x[2]):
            assert np.array_equal(x[4]["final_obs"][i], y[4]["final_obs"][i])
            assert y[4]["_final_obs"][i]
        ends += int(x[2].sum())
    assert ends >= n  # games ended and restarted in both
    assert vector.metadata["autoreset_mode"] == AutoresetMode.SAME_STEP


def test_vector_pong_truncates_and_refuses_bad_actions():
    envs = VectorPong(2, frame_shape=(40, 40), max_episode_steps=3, frame_difference=True)
    envs.reset(seed=0)
    out = [envs.step(np.array([0, 2])) for _ in range(3)]
    assert out[2][3].tolist() == [True, True] and not out[2][0].any()  # a new game's zeros
    assert out[2][4]["final_obs"][0].shape == (40, 40)
    with pytest.raises(ValueError, match=r"actions: expected integers in \{0, 1, 2\}"):
        envs.step(np.array([0, 3]))
    with pytest.raises(ValueError, match="actions: expected"):
        envs.step(np.array([0.0, 1.0]))


def _points(policy, opponent_speed=0.02, n=16, steps=1200):
    envs = VectorPong(n, frame_shape=(40, 40), opponent_speed=opponent_speed)
    envs.reset(seed=0)
    rng, won, lost = np.random.default_rng(0), 0, 0
    for _ in range(steps):
        _, r, *_ = envs.step(policy(envs.core, rng))
        won, lost = won + (r > 0).sum(), lost + (r < 0).sum()
    return won / max(won + lost, 1)  # no point at all (an endless rally): none won


def _aim(core, rng, offset):
    """Move the paddle towards ball_y + offset (offset away from the opponent: a steep shot)."""
    side = np.where(core.opponent_y < 0.5, -offset, offset)
    d = core.ball_y + side - core.agent_y
    return np.where(d < -0.02, 0, np.where(d > 0.02, 2, 1))


def test_the_tracking_opponent_is_beaten_by_steep_shots_only():
    random_play = _points(lambda core, rng: rng.integers(3, size=core.n))
    steep = _points(lambda core, rng: _aim(core, rng, 0.06))
    assert random_play < 0.25 < 0.75 < steep
    # a faster opponent returns more of the same steep shots
    assert _points(lambda core, rng: _aim(core, rng, 0.06), opponent_speed=0.03) < steep - 0.1
