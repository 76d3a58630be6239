"""Wrappers: episode and reward wrappers, and the observation wrappers."""

import math

import numpy as np
import pytest

from tinyrl.envs import (
    Box,
    CartPole,
    ClipReward,
    DiscretizeObservation,
    FrameDifference,
    FrameStack,
    GridWorld,
    RecordEpisodeStatistics,
    ResetNeeded,
    TimeLimit,
    TransformObservation,
    make,
)


def test_time_limit_truncates_and_then_refuses_to_step():
    env = TimeLimit(GridWorld(layout="4x3"), 3)
    env.reset(seed=0)
    flags = [env.step(3)[3] for _ in range(3)]  # left into the border: never terminal
    assert flags == [False, False, True]
    with pytest.raises(ResetNeeded, match="truncated after 3 steps"):
        env.step(3)
    env.reset()
    assert env.step(3)[3] is False
    with pytest.raises(ValueError, match="max_episode_steps: expected an int >= 1, got 0"):
        TimeLimit(CartPole(), 0)


def test_record_episode_statistics():
    env = RecordEpisodeStatistics(make("GridWorld-v0", max_episode_steps=5), buffer_length=2)
    for seed in range(3):
        env.reset(seed=seed)
        done = False
        while not done:
            _, _, terminated, truncated, info = env.step(3)
            done = terminated or truncated
        assert info["episode"]["l"] == 5 and info["episode"]["r"] == pytest.approx(-0.2)
    assert list(env.length_queue) == [5, 5] and env.episode_count == 3


def test_clip_reward():
    env = ClipReward(GridWorld(layout="cliff"), -1.0, 1.0)
    env.reset(seed=0)
    assert env.step(1)[1] == -1.0  # -100 from the cliff, clipped
    with pytest.raises(ValueError, match="max_reward: expected a number >= 1.0, got -1.0"):
        ClipReward(CartPole(), 1.0, -1.0)


def test_transform_observation():
    env = TransformObservation(CartPole(), lambda obs: 2 * obs)
    obs, _ = env.reset(seed=0)
    ref, _ = CartPole().reset(seed=0)
    assert np.array_equal(obs, 2 * ref) and env.observation_space == CartPole().observation_space
    with pytest.raises(TypeError, match="func: expected a callable, got int 3"):
        TransformObservation(CartPole(), 3)


def test_discretize_observation_buckets():
    base = make("CartPole-v1")
    high = [base.observation_space.high[0], 0.5, base.observation_space.high[2], math.radians(50)]
    env = DiscretizeObservation(base, buckets=(1, 1, 6, 12), low=[-h for h in high], high=high)
    assert env.observation_space.n == 72
    # equal-width buckets: theta in [-0.419, 0.419] cut in 6, theta_dot in [-0.873, 0.873] in 12
    cases = {
        (0.0, 0.0, 0.0, 0.0): (0, 0, 3, 6),
        (0.0, 0.0, -0.01, -0.01): (0, 0, 2, 5),
        (9.0, 9.0, 9.0, 9.0): (0, 0, 5, 11),
        (-9.0, -9.0, -9.0, -9.0): (0, 0, 0, 0),
        (0.0, 0.0, 0.15, -0.5): (0, 0, 4, 2),
    }
    for obs, bucket in cases.items():
        index = env.observation(np.array(obs, dtype=np.float32))
        assert env.bucket_of(index) == bucket, obs
        assert index == np.ravel_multi_index(bucket, (1, 1, 6, 12))
    obs, _ = env.reset(seed=0)
    assert env.observation_space.contains(obs)
    with pytest.raises(ValueError, match="low, high: expected finite bounds for every coordinate"):
        DiscretizeObservation(CartPole(), buckets=4)
    with pytest.raises(TypeError, match="Box observation space"):
        DiscretizeObservation(GridWorld(), buckets=2)
    for bad in ((1, 6, 12), 2.5, (1, 1, 0, 3)):
        with pytest.raises(
            ValueError,
            match=r"buckets: expected an int or 4 ints \(one per coordinate\), "
            r"each >= 1",
        ):
            DiscretizeObservation(base, buckets=bad, low=-1.0, high=1.0)


def _tutorial_discretize_state(obs, buckets, low, high):
    """The GameDev Academy tutorial's discretize_state, written out per coordinate."""
    ratios = [(obs[i] + abs(low[i])) / (high[i] - low[i]) for i in range(len(obs))]
    new_obs = [int(round((buckets[i] - 1) * ratios[i])) for i in range(len(obs))]
    return tuple(min(buckets[i] - 1, max(0, new_obs[i])) for i in range(len(obs)))


def test_discretize_round_rule_is_the_tutorials_and_floor_over_widened_bounds():
    base = make("CartPole-v1")
    high = np.array(
        [base.observation_space.high[0], 0.5, base.observation_space.high[2], math.radians(50)]
    )
    buckets = np.array([1, 1, 6, 12])
    rounded = DiscretizeObservation(
        base, buckets=tuple(buckets), low=-high, high=high, rule="round"
    )
    half = np.where(buckets > 1, high / np.maximum(buckets - 1, 1), 0.0)  # half a bucket
    widened = DiscretizeObservation(
        base, buckets=tuple(buckets), low=-high - half, high=high + half
    )
    points = np.random.default_rng(0).uniform(-1.2 * high, 1.2 * high, size=(5000, 4))
    for p in points:
        bucket = rounded.bucket_of(rounded.observation(p))
        assert bucket == _tutorial_discretize_state(p, buckets, -high, high)
        assert bucket == widened.bucket_of(widened.observation(p))
    with pytest.raises(
        ValueError, match="rule: expected one of 'floor', 'round', got str 'nearest'"
    ):
        DiscretizeObservation(base, buckets=2, low=-1.0, high=1.0, rule="nearest")


def test_discretize_agrees_with_gymnasiums_rule():
    gymnasium = pytest.importorskip("gymnasium")
    from gymnasium.wrappers import DiscretizeObservation as GymDiscretize

    space = gymnasium.spaces.Box(-1.0, 2.0, shape=(3,), dtype=np.float32)
    gym_env = gymnasium.make("CartPole-v1")
    gym_env = gymnasium.wrappers.TransformObservation(gym_env, lambda o: o[:3], space)
    theirs = GymDiscretize(gym_env, bins=(2, 3, 5))
    ours = DiscretizeObservation(
        TransformObservation(CartPole(), lambda o: o[:3], Box(-1.0, 2.0, shape=(3,))),
        buckets=(2, 3, 5),
    )
    points = np.random.default_rng(0).uniform(-1.5, 2.5, size=(500, 3)).astype(np.float32)
    assert [ours.observation(p) for p in points] == [theirs.observation(p) for p in points]


def test_frame_stack_pads_and_keeps_order():
    env = FrameStack(CartPole(), 3)
    first, _ = env.reset(seed=0)
    assert first.shape == (3, 4) and np.array_equal(first[0], first[2])
    second = env.step(1)[0]
    assert np.array_equal(second[1], first[2]) and second is not first
    assert env.observation_space.shape == (3, 4)
    zero = FrameStack(CartPole(), 2, padding="zero").reset(seed=0)[0]
    assert np.all(zero[0] == 0) and np.array_equal(zero[1], first[2])
    with pytest.raises(ValueError, match="stack_size: expected an int >= 1, got 0"):
        FrameStack(CartPole(), 0)


def test_frame_difference():
    env = FrameDifference(CartPole())
    zeros, _ = env.reset(seed=0)
    raw = CartPole()
    start, _ = raw.reset(seed=0)
    nxt = raw.step(0)[0]
    assert np.all(zeros == 0) and zeros.dtype == np.float32
    np.testing.assert_array_equal(env.step(0)[0], nxt - start)
    assert np.all(np.isinf(env.observation_space.high[[1, 3]]))
    assert env.observation_space.high[0] == pytest.approx(9.6)
