"""PPO's plain functions against references: a per-step GAE loop, equation (23), closed forms
of the Gaussian and categorical log-probabilities and entropies, and finite differences."""

import math

import numpy as np
import pytest

from tinyrl.agents.ppo import (
    categorical_entropy,
    categorical_entropy_gradient,
    categorical_log_prob,
    categorical_log_prob_gradient,
    clipped_surrogate,
    clipped_surrogate_g,
    clipped_surrogate_gradient,
    g,
    gae,
    gaussian_entropy,
    gaussian_log_prob,
    gaussian_log_prob_gradient,
)


def gae_reference(r, v, v_next, term, trunc, gamma, lam):
    """A_t = sum_l (gamma lam)^l delta_{t+l} up to the end of t's episode, one number at a time."""
    T = len(r)
    A = np.zeros(T)
    for t in range(T):
        total, weight = 0.0, 1.0
        for k in range(t, T):
            bootstrap = 0.0 if term[k] else gamma * v_next[k]
            total += weight * (r[k] + bootstrap - v[k])
            if term[k] or trunc[k]:
                break  # the next row is another episode
            weight *= gamma * lam
        A[t] = total
    return A


def random_rollout(rng, T, N):
    r, v, v_next = rng.normal(size=(3, T, N))
    term = rng.random((T, N)) < 0.1
    trunc = (rng.random((T, N)) < 0.1) & ~term
    term[3, 0], trunc[5, 0], trunc[T - 1, 1] = True, True, True  # every boundary is there
    return r, v, v_next, term, trunc


@pytest.mark.parametrize("gamma, lam", [(0.99, 0.95), (0.9, 0.0), (1.0, 1.0), (0.5, 0.7)])
def test_gae_equals_the_plain_loop_per_copy(gamma, lam):
    r, v, v_next, term, trunc = random_rollout(np.random.default_rng(0), 40, 3)
    A = gae(r, v, v_next, term, trunc, gamma, lam)
    assert A.shape == (40, 3)
    for i in range(3):  # each copy of the vector env is its own sequence
        ref = gae_reference(r[:, i], v[:, i], v_next[:, i], term[:, i], trunc[:, i], gamma, lam)
        np.testing.assert_allclose(A[:, i], ref, rtol=1e-12, atol=1e-12)
        np.testing.assert_array_equal(
            gae(r[:, i], v[:, i], v_next[:, i], term[:, i], trunc[:, i], gamma, lam), A[:, i]
        )


def test_gae_terminated_does_not_bootstrap_truncated_does():
    r, v, v_next = np.array([1.0]), np.array([0.5]), np.array([10.0])
    no, yes = np.array([False]), np.array([True])
    assert gae(r, v, v_next, yes, no, 0.9, 0.95)[0] == 1.0 - 0.5  # s' terminal: worth 0
    assert gae(r, v, v_next, no, yes, 0.9, 0.95)[0] == 1.0 + 0.9 * 10.0 - 0.5  # V(s') counts


def test_gae_trace_stops_at_episode_ends_and_lambda_zero_is_the_td_error():
    r = np.array([1.0, 2.0, 3.0])
    v, v_next = np.zeros(3), np.zeros(3)
    trunc = np.array([False, True, False])
    A = gae(r, v, v_next, np.zeros(3, bool), trunc, 1.0, 1.0)
    np.testing.assert_array_equal(A, [3.0, 2.0, 3.0])  # row 2 never reaches back to row 1
    rng = np.random.default_rng(1)
    r, v, v_next, term, trunc = random_rollout(rng, 20, 2)
    delta = r + 0.9 * ~term * v_next - v
    np.testing.assert_allclose(gae(r, v, v_next, term, trunc, 0.9, 0.0), delta, atol=1e-15)


EPS = 0.2
RATIOS = np.concatenate([np.linspace(0.0, 2.0, 201), [1 - EPS, 1 + EPS]])


@pytest.mark.parametrize("A", [2.5, -1.5, 0.0])
def test_g_form_is_equation_23_bit_for_bit(A):
    adv = np.full_like(RATIOS, A)
    np.testing.assert_array_equal(
        clipped_surrogate(RATIOS, adv, EPS), clipped_surrogate_g(RATIOS, adv, EPS)
    )
    np.testing.assert_array_equal(g(EPS, adv), (1 + EPS) * adv if A >= 0 else (1 - EPS) * adv)


def test_the_two_cases_of_the_thesis():
    r = RATIOS
    pos, neg = np.full_like(r, 2.0), np.full_like(r, -2.0)
    np.testing.assert_array_equal(clipped_surrogate(r, pos, EPS), np.minimum(r, 1 + EPS) * 2.0)
    np.testing.assert_array_equal(clipped_surrogate(r, neg, EPS), np.maximum(r, 1 - EPS) * -2.0)


def test_gradient_is_zero_exactly_where_clipped_in_the_advantages_direction():
    rng = np.random.default_rng(2)
    r = rng.uniform(0.0, 2.0, 2000)
    A = rng.normal(size=2000)
    grad = clipped_surrogate_gradient(r, A, EPS)
    clipped = ((A > 0) & (r > 1 + EPS)) | ((A < 0) & (r < 1 - EPS))
    np.testing.assert_array_equal(grad == 0, clipped)
    np.testing.assert_array_equal(grad[~clipped], A[~clipped])  # elsewhere dL/dr = A
    # ... including the side that is *not* clipped: A > 0 with r < 1 - eps still pushes r up
    assert np.all(grad[(A > 0) & (r < 1 - EPS)] > 0)
    h = 1e-6  # central differences, away from the kinks
    away = np.abs(r - (1 + EPS)) > 1e-3
    away &= np.abs(r - (1 - EPS)) > 1e-3
    numeric = (clipped_surrogate(r + h, A, EPS) - clipped_surrogate(r - h, A, EPS)) / (2 * h)
    np.testing.assert_allclose(grad[away], numeric[away], atol=1e-6)


def test_gaussian_log_prob_and_entropy_match_closed_forms():
    rng = np.random.default_rng(3)
    mu, a = rng.normal(size=(2, 50, 3))
    log_std = np.array([-0.5, 0.0, 0.7])
    sigma = np.exp(log_std)
    density = np.prod(
        np.exp(-((a - mu) ** 2) / (2 * sigma**2)) / (sigma * math.sqrt(2 * math.pi)), axis=1
    )
    np.testing.assert_allclose(gaussian_log_prob(a, mu, log_std), np.log(density), rtol=1e-12)
    closed = np.sum(0.5 * np.log(2 * math.pi * math.e * sigma**2))
    assert gaussian_entropy(log_std) == pytest.approx(closed, rel=1e-14)
    samples = mu[:1] + sigma * rng.standard_normal((200_000, 3))  # H = -E log p
    mc = -gaussian_log_prob(samples, mu[:1], log_std).mean()
    assert mc == pytest.approx(closed, abs=0.02)


def test_gaussian_log_prob_gradient_by_finite_differences():
    rng = np.random.default_rng(4)
    mu, a = rng.normal(size=(2, 6, 2))
    log_std = np.array([0.3, -0.4])
    dmu, dls = gaussian_log_prob_gradient(a, mu, log_std)
    h = 1e-6
    for j in range(2):
        e = np.zeros(2)
        e[j] = h
        num_mu = (gaussian_log_prob(a, mu + e, log_std) - gaussian_log_prob(a, mu - e, log_std)) / (
            2 * h
        )
        num_ls = (gaussian_log_prob(a, mu, log_std + e) - gaussian_log_prob(a, mu, log_std - e)) / (
            2 * h
        )
        np.testing.assert_allclose(dmu[:, j], num_mu, rtol=1e-6, atol=1e-8)
        np.testing.assert_allclose(dls[:, j], num_ls, rtol=1e-6, atol=1e-8)


def test_categorical_against_softmax_and_finite_differences():
    rng = np.random.default_rng(5)
    logits = rng.normal(size=(7, 4)) * 3
    logits[0] += 800.0  # stable: no overflow
    actions = rng.integers(0, 4, 7)
    p = np.exp(logits - logits.max(1, keepdims=True))
    p /= p.sum(1, keepdims=True)
    np.testing.assert_allclose(categorical_log_prob(logits, actions), np.log(p[range(7), actions]))
    np.testing.assert_allclose(categorical_entropy(logits), -(p * np.log(p)).sum(1), atol=1e-12)
    gl, gh, h = (
        categorical_log_prob_gradient(logits, actions),
        categorical_entropy_gradient(logits),
        1e-6,
    )
    for k in range(4):
        e = np.zeros(4)
        e[k] = h
        num = (
            categorical_log_prob(logits + e, actions) - categorical_log_prob(logits - e, actions)
        ) / (2 * h)
        np.testing.assert_allclose(gl[:, k], num, atol=1e-7)
        num = (categorical_entropy(logits + e) - categorical_entropy(logits - e)) / (2 * h)
        np.testing.assert_allclose(gh[:, k], num, atol=1e-7)
