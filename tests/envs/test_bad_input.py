"""Bad arguments to envs, spaces and wrappers, each once accepted or refused without its name."""

import numpy as np
import pytest

from tinyrl._checks import ArgumentTypeError
from tinyrl.envs import (
    CartPole,
    ClipReward,
    GridWorld,
    MultiDiscrete,
    RecordEpisodeStatistics,
    SyncVectorEnv,
)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (  # was parsed
            {"success_prob": "0.8"},
            r"success_prob: expected a number in \[0, 1\], got str '0.8'",
        ),
        ({"living_reward": True}, "living_reward: expected a finite number, got bool True"),
        ({"cliff_reward": "-100"}, "cliff_reward: expected a finite number, got str '-100'"),
        ({"living_reward": float("nan")}, "living_reward: expected a finite number, got nan"),
    ],
)
def test_gridworld_numbers_are_numbers(kwargs, match):
    with pytest.raises(ValueError, match=match):
        GridWorld(**kwargs)


def test_gridworld_cell_of_takes_an_int_state():
    env = GridWorld()
    with pytest.raises(
        ArgumentTypeError, match="state: expected an int in \\[0, 10\\], got float 1.7"
    ):
        env.cell_of(1.7)  # was state 1's cell
    assert env.cell_of(np.int64(1)) == env.cell_of(1)


def test_record_episode_statistics_buffer_length_is_an_int():
    with pytest.raises(
        ArgumentTypeError, match="buffer_length: expected an int >= 1, got bool True"
    ):
        RecordEpisodeStatistics(CartPole(), buffer_length=True)  # was a buffer of 1


def test_sync_vector_env_seed_is_an_int_or_a_list():
    envs = SyncVectorEnv([CartPole, CartPole])
    with pytest.raises(
        ArgumentTypeError, match="seed: expected an int >= 0 or None, got bool True"
    ):
        envs.reset(seed=True)  # was seeds 1, 2
    with pytest.raises(
        ArgumentTypeError, match="seed: expected an int >= 0 or None, got float 1.5"
    ):
        envs.reset(seed=1.5)


def test_multi_discrete_nvec_is_ints():
    with pytest.raises(ValueError, match=r"nvec: expected a non-empty 1-d sequence of ints >= 1"):
        MultiDiscrete([2.7, 3])  # was [2, 3]


def test_cartpole_reset_bounds_and_clip_reward_bounds_are_numbers():
    with pytest.raises(
        ArgumentTypeError, match=r"options\['low'\]: expected a finite number, got str"
    ):
        CartPole().reset(seed=0, options={"low": "a"})  # was a bare TypeError
    with pytest.raises(ValueError, match=r"options\['high'\]: expected a number >= 0.1, got -0.1"):
        CartPole().reset(seed=0, options={"low": 0.1, "high": -0.1})
    with pytest.raises(
        ArgumentTypeError, match="min_reward: expected a finite number, got str 'a'"
    ):
        ClipReward(CartPole(), "a", 1.0)  # was a bare TypeError
