"""make / register and the spaces."""

import numpy as np
import pytest

from tinyrl.envs import (
    Box,
    CartPole,
    Discrete,
    GridWorld,
    MultiDiscrete,
    TimeLimit,
    make,
    register,
    registry,
)


def test_make_applies_the_registered_time_limit():
    env = make("CartPole-v1")
    assert isinstance(env, TimeLimit) and env.max_episode_steps == 500
    assert isinstance(env.unwrapped, CartPole) and env.unwrapped.spec.id == "CartPole-v1"
    assert make("CartPole-v0").max_episode_steps == 200
    assert make("CartPole-v1", max_episode_steps=20).max_episode_steps == 20
    grid = make("GridWorld-v0", layout="cliff")
    assert isinstance(grid, GridWorld) and grid.shape == (4, 12)  # no limit registered
    assert make("tinyrl/GridWorld-v0").spec.kwargs == {"layout": "4x3"}


def test_register_and_unknown_ids():
    register("TinyRoom-v0", lambda **kw: GridWorld(layout=["S+"], **kw), max_episode_steps=7)
    try:
        env = make("TinyRoom-v0", success_prob=1.0)
        env.reset(seed=0)
        assert env.step(1)[1:3] == (pytest.approx(0.96), True)
    finally:
        del registry["TinyRoom-v0"]
    with pytest.raises(
        ValueError, match=r"no environment registered with id='Pong-v9'; known ids: \["
    ):
        make("Pong-v9")
    with pytest.raises(ValueError, match="gymnasium.make"):
        make("ALE/Pong-v5")
    with pytest.raises(ValueError, match="'Name-vN'"):
        register("NoVersion", CartPole)


def test_discrete_space_matches_gymnasium_sampling():
    gymnasium = pytest.importorskip("gymnasium")
    ours, theirs = Discrete(5, start=2), gymnasium.spaces.Discrete(5, start=2)
    assert ours.seed(3) == [3]
    theirs.seed(3)
    assert [int(ours.sample()) for _ in range(50)] == [int(theirs.sample()) for _ in range(50)]
    assert ours.contains(np.int32(6)) and ours.contains(2) and not ours.contains(7)
    assert not ours.contains(3.0) and not ours.contains(np.array([3]))
    with pytest.raises(ValueError, match="n: expected an int >= 1"):
        Discrete(0)


def test_box_and_multidiscrete():
    box = Box(np.array([-1.0, 0.0]), np.array([1.0, np.inf]), seed=0)
    samples = np.array([box.sample() for _ in range(200)])
    assert samples.dtype == np.float32 and samples.shape == (200, 2)
    assert np.all(np.abs(samples[:, 0]) <= 1) and np.all(samples[:, 1] >= 0)
    assert box.contains(np.array([0.5, 3.0], dtype=np.float32))
    assert not box.contains(np.array([2.0, 3.0], dtype=np.float32))
    assert not box.contains(np.zeros(3, dtype=np.float32)) and not box.is_bounded()
    with pytest.raises(ValueError, match="low <= high"):
        Box(1.0, -1.0, shape=(2,))
    with pytest.raises(
        ValueError, match=r"low, high: expected finite bounds for an integer dtype \(int64\)"
    ):
        Box(0, np.inf, shape=(2,), dtype=np.int64)  # inf cannot be stored in an int
    with pytest.raises(ValueError, match="low, high: expected bounds that are not NaN"):
        Box(np.nan, 1.0, shape=(2,))
    pixels = Box(0, 255, shape=(2, 2), dtype=np.uint8, seed=0)
    assert pixels.high.dtype == np.uint8 and pixels.high.max() == 255 and pixels.is_bounded()
    multi = MultiDiscrete([2, 3], seed=0)
    assert multi.contains(multi.sample()) and not multi.contains(np.array([2, 0]))


def test_an_unknown_id_suggests_the_closest_one_case_insensitively():
    from tinyrl.envs.registry import closest_id

    ids = sorted(registry)
    assert closest_id("cartpole-v1", ids) == "CartPole-v1"
    assert closest_id("CARTPOLE-V0", ids) == "CartPole-v0"
    assert closest_id("CartPol-v1", ids) == "CartPole-v1"
    assert closest_id("gridworld", ids) == "GridWorld-v0"
    assert closest_id("racetrack-v1", ids) == "RaceTrack-v0"
    assert closest_id("MountainCarContinuous-v0", ids) is None
    with pytest.raises(ValueError, match=r"known ids: \[.*\]; did you mean 'CartPole-v1'\?$"):
        make("cartpole-v1")
    with pytest.raises(ValueError, match=r"known ids: \[[^\]]*\]$"):
        make("MountainCarContinuous-v0")  # nothing close: no guess
    with pytest.raises(ValueError, match=r"gymnasium\.make\)$"):
        make("ALE/Pong-v5")  # a Gymnasium id is not a typo of Pong-v0
