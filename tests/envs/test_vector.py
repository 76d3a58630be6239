"""Vector envs against gymnasium's (same seeds and actions give identical arrays)."""

import numpy as np
import pytest

from tinyrl.envs import AutoresetMode, CartPole, GridWorld, SyncVectorEnv, VectorCartPole, make

gymnasium = pytest.importorskip("gymnasium")


def _assert_same_run(ours, theirs, num_envs, steps, seed):
    a, _ = ours.reset(seed=seed)
    b, _ = theirs.reset(seed=seed)
    assert np.array_equal(a, b) and a.dtype == b.dtype and a.shape == (num_envs, 4)
    rng = np.random.default_rng(seed)
    done_seen = 0
    for t in range(steps):
        actions = rng.integers(2, size=num_envs)
        mine, ref = ours.step(actions), theirs.step(actions)
        for name, x, y in zip(("obs", "reward", "terminated", "truncated"), mine[:4], ref[:4]):
            assert np.array_equal(x, y) and x.dtype == y.dtype, f"step {t}: {name} differs"
        done_seen += int(np.sum(mine[2] | mine[3]))
    return done_seen


@pytest.mark.parametrize("num_envs", [1, 5, 64])
def test_vector_cartpole_is_gymnasiums_cartpole_vector_env(num_envs):
    theirs = gymnasium.make_vec(
        "CartPole-v1", num_envs=num_envs, vectorization_mode="vector_entry_point"
    )
    ends = _assert_same_run(VectorCartPole(num_envs), theirs, num_envs, steps=600, seed=num_envs)
    assert ends > num_envs  # autoresets were exercised


def test_vector_cartpole_truncates_and_autoresets_next_step():
    envs = VectorCartPole(2, max_episode_steps=3)
    envs.reset(seed=0)
    steps = [envs.step(np.array([0, 1])) for _ in range(4)]
    assert [s[3].tolist() for s in steps] == [
        [False, False],
        [False, False],
        [True, True],
        [False, False],
    ]
    assert steps[3][1].tolist() == [0.0, 0.0]  # the reset step gives reward 0
    assert np.all(np.abs(steps[3][0]) <= 0.05)  # and a fresh start
    assert envs.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP == "NextStep"
    with pytest.raises(ValueError, match=r"integers in \{0, 1\} of shape \(2,\)"):
        envs.step(np.array([0, 2]))
    with pytest.raises(ValueError, match="shape"):
        envs.step(np.array([0, 1, 1]))


def test_sync_vector_env_is_gymnasiums_sync_vector_env():
    ours = SyncVectorEnv([lambda: make("CartPole-v1") for _ in range(4)])
    theirs = gymnasium.vector.SyncVectorEnv(
        [lambda: gymnasium.make("CartPole-v1") for _ in range(4)]
    )
    assert _assert_same_run(ours, theirs, 4, steps=300, seed=11) > 4
    assert ours.observation_space.shape == (4, 4) and ours.action_space.nvec.tolist() == [2] * 4


def test_sync_vector_env_same_step_mode_and_infos():
    envs = SyncVectorEnv(
        [lambda: make("GridWorld-v0", layout="cliff") for _ in range(2)], autoreset_mode="SameStep"
    )
    obs, info = envs.reset(seed=[0, 1])
    assert obs.tolist() == [envs.envs[0].unwrapped.start_state] * 2 and info == {}
    # walk copy 0 up, right x 11, down; copy 1 just bumps left
    plan = [0] + [1] * 11 + [2]
    for action in plan:
        obs, reward, terminated, truncated, info = envs.step(np.array([action, 3]))
    assert terminated.tolist() == [True, False]
    assert info["_final_obs"].tolist() == [True, False]
    goal = envs.envs[0].unwrapped.state_of((3, 11))
    assert info["final_obs"][0] == goal and obs[0] == envs.envs[0].unwrapped.start_state
    with pytest.raises(
        ValueError, match="autoreset_mode: expected one of 'NextStep', 'SameStep', got str 'later'"
    ):
        SyncVectorEnv([CartPole], autoreset_mode="later")
    with pytest.raises(ValueError, match="env 1 has spaces"):
        SyncVectorEnv([CartPole, GridWorld])


def test_sync_vector_env_runs_gymnasium_envs():
    envs = SyncVectorEnv([lambda: gymnasium.make("CartPole-v1") for _ in range(3)])
    obs, _ = envs.reset(seed=0)
    ref, _ = CartPole().reset(seed=2)
    assert np.array_equal(obs[2], ref)
    assert envs.step(np.array([0, 1, 0]))[1].tolist() == [1.0, 1.0, 1.0]
