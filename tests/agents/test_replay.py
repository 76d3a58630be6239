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
        buf.add(np.full(obs_dim, t), action=t, reward=10.0 * t, next_obs=np.full(obs_dim, t + 1),
                terminated=t % 3 == 0, truncated=t % 5 == 0)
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
    with pytest.raises(ValueError, match="capacity must be a positive int"):
        ReplayBuffer(capacity, obs_shape=(4,))


def test_bad_rng():
    with pytest.raises(TypeError, match="rng must be a numpy.random.Generator"):
        ReplayBuffer(4, obs_shape=(4,), rng=np.random.RandomState(0))


def test_wrong_observation_shape():
    buf = ReplayBuffer(4, obs_shape=(4,))
    with pytest.raises(ValueError, match=r"obs must have shape \(4,\), got \(3,\)"):
        buf.add(np.zeros(3), 0, 0.0, np.zeros(4), False)
    with pytest.raises(ValueError, match=r"next_obs must have shape \(4,\), got \(\)"):
        buf.add(np.zeros(4), 0, 0.0, 0.0, False)


def test_sample_errors():
    buf = ReplayBuffer(4, obs_shape=(4,))
    with pytest.raises(ValueError, match="empty ReplayBuffer"):
        buf.sample(2)
    buf.add(np.zeros(4), 0, 0.0, np.zeros(4), False)
    with pytest.raises(ValueError, match="batch_size must be a positive int, got 0"):
        buf.sample(0)
    with pytest.raises(ValueError, match="out holds 3 transitions, expected batch_size=2"):
        buf.sample(2, out=buf.empty_batch(3))
