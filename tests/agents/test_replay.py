"""ReplayBuffer: ring-buffer order, memory, seeded uniform sampling, errors."""

import doctest

import numpy as np
import pytest

import tinyrl.agents.replay as replay_module
from tinyrl.agents.replay import ReplayBuffer


def filled(capacity, n, obs_dim=3, seed=0):
    """A buffer holding transitions t = 0..n-1 whose every field encodes t."""
    buf = ReplayBuffer(capacity, obs_shape=(obs_dim,), seed=seed)
    for t in range(n):
        buf.add(
            np.full(obs_dim, t),
            action=t,
            reward=10.0 * t,
            next_obs=np.full(obs_dim, t + 1),
            terminated=t % 3 == 0,
            truncated=t % 5 == 0,
        )
    return buf


def test_module_doctest():
    result = doctest.testmod(replay_module)
    assert result.attempted > 0 and result.failed == 0


def test_length_grows_then_stays_at_capacity():
    buf = ReplayBuffer(4, obs_shape=(2,))
    assert len(buf) == 0 and buf.capacity == 4
    for t in range(6):
        buf.add([t, t], 0, 0.0, [t, t], False)
        assert len(buf) == min(t + 1, 4)


def test_ring_buffer_overwrites_the_oldest_transition():
    buf = filled(capacity=4, n=6)
    # rows 0 and 1 held t = 0 and 1; t = 4 and 5 overwrote them, in that order
    np.testing.assert_array_equal(buf.actions, [4, 5, 2, 3])
    np.testing.assert_array_equal(buf.obs[:, 0], [4, 5, 2, 3])
    np.testing.assert_array_equal(buf.next_obs[:, 0], [5, 6, 3, 4])


def test_nbytes_counts_every_preallocated_array():
    buf = ReplayBuffer(1000, obs_shape=(4,), dtype=np.float32)
    # 2 obs arrays * 4 floats * 4 B + int64 action + float32 reward + 2 bools, per row
    assert buf.nbytes == 1000 * (2 * 4 * 4 + 8 + 4 + 1 + 1)
    assert ReplayBuffer(1000, obs_shape=(4,), dtype=np.float64).nbytes > buf.nbytes
    assert "nbytes=" in repr(buf)


def test_sampled_rows_are_whole_transitions():
    buf = filled(capacity=50, n=30)
    batch = buf.sample(200)
    t = batch.actions  # every field of a transition encodes its time step t
    assert batch.obs.shape == (200, 3) and batch.next_obs.shape == (200, 3)
    np.testing.assert_array_equal(batch.obs, np.repeat(t[:, None], 3, axis=1))
    np.testing.assert_array_equal(batch.next_obs[:, 0], t + 1)
    np.testing.assert_array_equal(batch.rewards, 10.0 * t)
    np.testing.assert_array_equal(batch.terminated, t % 3 == 0)
    np.testing.assert_array_equal(batch.truncated, t % 5 == 0)


def test_samples_only_filled_rows():
    batch = filled(capacity=1000, n=7).sample(500)
    assert batch.actions.min() >= 0 and batch.actions.max() <= 6


def test_sampling_is_uniform():
    n, draws = 20, 100_000
    counts = np.bincount(filled(capacity=n, n=n).sample(draws).actions, minlength=n)
    # chi-square statistic with 19 degrees of freedom; 43.8 is its 0.999 quantile
    expected = draws / n
    assert ((counts - expected) ** 2 / expected).sum() < 43.8


def test_sampling_is_seeded():
    a = filled(capacity=100, n=100, seed=3).sample(32)
    b = filled(capacity=100, n=100, seed=3).sample(32)
    c = filled(capacity=100, n=100, seed=4).sample(32)
    np.testing.assert_array_equal(a.actions, b.actions)
    assert not np.array_equal(a.actions, c.actions)


def test_sample_into_preallocated_batch():
    buf = filled(capacity=100, n=100)
    out = buf.empty_batch(16)
    assert buf.sample(16, out=out) is out
    obs_before = out.obs
    buf.sample(16, out=out)
    assert out.obs is obs_before and len(out) == 16
    np.testing.assert_array_equal(out.obs[:, 0], out.actions)


def test_sample_copies_rows_out_of_storage():
    buf = filled(capacity=10, n=10)
    batch = buf.sample(5)
    batch.obs[:] = -1.0
    assert buf.obs.min() >= 0.0


def test_stores_observations_in_the_requested_dtype():
    buf = ReplayBuffer(8, obs_shape=(2, 3), dtype=np.float64)
    buf.add(np.ones((2, 3)), 1, 0.5, np.zeros((2, 3)), True)
    batch = buf.sample(4)
    assert batch.obs.dtype == np.float64 and batch.obs.shape == (4, 2, 3)
    assert batch.actions.dtype == np.int64 and batch.terminated.all()


@pytest.mark.parametrize("capacity", [0, -5, 2.5, True, "10"])
def test_bad_capacity(capacity):
    with pytest.raises(ValueError, match="^capacity: expected an int >= 1, got "):
        ReplayBuffer(capacity, obs_shape=(4,))


def test_bad_rng():
    with pytest.raises(TypeError, match="^rng: expected a numpy.random.Generator or None, got "):
        ReplayBuffer(4, obs_shape=(4,), rng=np.random.RandomState(0))


def test_wrong_observation_shape():
    buf = ReplayBuffer(4, obs_shape=(4,))
    with pytest.raises(
        ValueError,
        match=r"^obs: expected an array of shape \(4,\), got shape "
        r"\(3,\)$",
    ):
        buf.add(np.zeros(3), 0, 0.0, np.zeros(4), False)
    with pytest.raises(
        ValueError,
        match=r"^next_obs: expected an array of shape \(4,\), got "
        r"shape \(\)$",
    ):
        buf.add(np.zeros(4), 0, 0.0, 0.0, False)


def test_sample_errors():
    buf = ReplayBuffer(4, obs_shape=(4,))
    with pytest.raises(ValueError, match="empty ReplayBuffer"):
        buf.sample(2)
    buf.add(np.zeros(4), 0, 0.0, np.zeros(4), False)
    with pytest.raises(ValueError, match="^batch_size: expected an int >= 1, got 0$"):
        buf.sample(0)
    with pytest.raises(ValueError, match="out holds 3 transitions, expected batch_size=2"):
        buf.sample(2, out=buf.empty_batch(3))


@pytest.mark.parametrize("obs_shape", [(-4,), (0,), (4, 2.5), "4", ((2, 3),)])
def test_bad_obs_shape_is_named(obs_shape):
    with pytest.raises(ValueError, match="^obs_shape: expected a tuple of ints >= 1, got "):
        ReplayBuffer(4, obs_shape=obs_shape)


@pytest.mark.parametrize(
    "action, n_actions, match",
    [
        (2.7, None, r"^action: expected an int >= 0, got float 2.7$"),  # used to store 2
        (-1, None, r"^action: expected an int >= 0, got -1$"),
        (3, 3, r"^action: expected an int in \[0, 2\], got 3$"),
        (np.bool_(True), 3, "got bool True$"),
    ],
)
def test_actions_must_be_indices_in_the_space(action, n_actions, match):
    buf = ReplayBuffer(4, obs_shape=(2,), n_actions=n_actions)
    with pytest.raises(ValueError, match=match):
        buf.add(np.zeros(2), action, 0.0, np.zeros(2), False)
    assert len(buf) == 0
    buf.add(np.zeros(2), np.int32(2), 0.0, np.zeros(2), False)
    assert buf.actions[0] == 2


@pytest.mark.parametrize(
    "obs, reward, next_obs, match",
    [
        ([0.0, np.nan], 0.0, [0.0, 0.0], r"^obs: expected finite values, got nan at index 1$"),
        (
            [0.0, 0.0],
            0.0,
            [-np.inf, 0.0],
            r"^next_obs: expected finite values, got -inf at index 0$",
        ),
        ([0.0, 0.0], np.inf, [0.0, 0.0], r"^reward: expected a finite number, got inf$"),
        ([0.0, 0.0], "1", [0.0, 0.0], r"^reward: expected a finite number, got str '1'$"),
    ],
)
def test_non_finite_transitions_are_refused(obs, reward, next_obs, match):
    buf = ReplayBuffer(4, obs_shape=(2,))
    with pytest.raises(ValueError, match=match):
        buf.add(np.array(obs), 0, reward, np.array(next_obs), False)
    assert len(buf) == 0


def test_huge_finite_values_are_stored():
    """The cheap finite test (a dot product) may overflow; then the exact test decides."""
    buf = ReplayBuffer(4, obs_shape=(2,), dtype=np.float64)
    buf.add(np.array([1e200, 0.0]), 0, 1.0, np.array([1e200, 1.0]), False)
    assert len(buf) == 1 and buf.obs[0, 0] == 1e200


@pytest.mark.parametrize("reward", [True, np.bool_(False), np.array([1.0]), None], ids=repr)
def test_a_reward_that_is_not_a_number_is_refused_also_on_the_fast_path(reward):
    buf = ReplayBuffer(4, obs_shape=(2,))
    with pytest.raises(ValueError, match=r"^reward: expected a finite number, got "):
        buf.add(np.zeros(2), 0, reward, np.zeros(2), False)  # True used to be stored as 1
    assert len(buf) == 0


@pytest.mark.parametrize("reward", [1, np.int64(-2), np.float32(0.5), np.float64(0.25)], ids=repr)
def test_ints_and_numpy_rewards_are_stored(reward):
    buf = ReplayBuffer(4, obs_shape=(2,))
    buf.add(np.zeros(2), 0, reward, np.zeros(2), False)
    assert buf.rewards[0] == reward


@pytest.mark.parametrize("name", ["terminated", "truncated"])
@pytest.mark.parametrize("flag", ["False", None, 0, 1.0, np.array([False])], ids=repr)
def test_flags_must_be_bools(name, flag):
    buf = ReplayBuffer(4, obs_shape=(2,))
    flags = {"terminated": False, "truncated": False, name: flag}
    with pytest.raises(ValueError, match=rf"^{name}: expected a bool \(True or False\), got "):
        buf.add(np.zeros(2), 0, 0.0, np.zeros(2), **flags)  # "False" used to be stored True
    assert len(buf) == 0
    buf.add(np.zeros(2), 0, 0.0, np.zeros(2), np.bool_(True), np.array(True))
    assert buf.terminated[0] and buf.truncated[0]


def test_a_capacity_beyond_the_memory_is_refused_before_allocating():
    with pytest.raises(ValueError, match=r"^capacity: expected an int <= \d+ \(transitions of "):
        ReplayBuffer(10**13, obs_shape=(4,))  # used to raise a bare MemoryError


@pytest.mark.parametrize("seed", [-1, 1.5, "0"], ids=repr)
def test_seed_is_checked(seed):
    with pytest.raises(ValueError, match=r"^seed: expected an int >= 0 or None, got "):
        ReplayBuffer(4, obs_shape=(2,), seed=seed)  # used to be numpy's message
