"""Generalized state-dependent exploration (gSDE; Raffin, Kober and Stulp, 2021) as plain functions.

PPO's usual Gaussian policy draws fresh noise at every step, a ~ N(mu(s), sigma^2): on
Pendulum-v1 the noise of consecutive steps cancels out, and some seeds never find the
swing that pumps the pendulum up. gSDE makes the noise a function of the state, held
fixed for a few steps: with phi(s) the policy network's last hidden layer (its features,
shape (F,)) and an *exploration matrix* E of shape (F, act_dim),

    a = mu(s) + phi(s) E,          E_ij ~ N(0, sigma_ij^2),   sigma = exp(log_std) (F, act_dim)

E is drawn for every copy of the environment, and drawn again every ``sde_sample_freq``
steps, so neighbouring states get neighbouring noise. Given s, a is Gaussian with mean mu(s)
and per-dimension variance

    v_j(s) = sum_i phi_i(s)^2 sigma_ij^2,

so that log pi, its gradients and the entropy are those of a diagonal Gaussian with
sigma_j(s) = sqrt(v_j(s)):

    log pi(a|s)          = sum_j [ -(a_j - mu_j)^2 / (2 v_j) - log(v_j) / 2 - log(2 pi) / 2 ]
    d log pi / d mu_j    = (a_j - mu_j) / v_j
    d log pi / d log s_ij = (z_j^2 - 1) phi_i^2 sigma_ij^2 / v_j,   z_j = (a_j - mu_j) / sqrt(v_j)
    H(s)                 = sum_j [ log(v_j) / 2 + log(2 pi e) / 2 ],
    d H / d log s_ij     = phi_i^2 sigma_ij^2 / v_j

The features are treated as constants here (Stable-Baselines3's default,
``learn_features=False``): the variance trains log_std only, mu(s) trains the network.

>>> phi = np.array([[1.0, 0.0], [0.0, 2.0]]); log_std = np.zeros((2, 1))
>>> sde_variance(phi, log_std).tolist()
[[1.0], [4.0]]
"""

from __future__ import annotations

import math

import numpy as np

__all__ = [
    "sde_variance",
    "sde_noise",
    "sde_log_prob",
    "sde_log_prob_gradient",
    "sde_entropy",
    "sde_entropy_gradient",
    "sample_exploration_matrices",
]

LOG_2PI = math.log(2.0 * math.pi)


def sde_variance(phi, log_std):
    """v(s) of shape (B, act_dim) from features phi (B, F) and log_std (F, act_dim)."""
    return (phi * phi) @ np.exp(2.0 * log_std)


def sde_noise(phi, matrices):
    """phi(s) E for each copy: phi (N, F), matrices (N, F, act_dim) -> (N, act_dim)."""
    return np.einsum("nf,nfa->na", phi, matrices)


def sample_exploration_matrices(rng, log_std, n):
    """n exploration matrices E ~ N(0, sigma^2), shape (n, F, act_dim)."""
    return rng.standard_normal((n, *log_std.shape)) * np.exp(log_std)


def sde_log_prob(a, mu, phi, log_std):
    """log pi(a|s) of shape (B,): a and mu (B, act_dim), phi (B, F), log_std (F, act_dim)."""
    v = sde_variance(phi, log_std)
    return -0.5 * (((a - mu) ** 2) / v + np.log(v) + LOG_2PI).sum(axis=-1)


def sde_log_prob_gradient(a, mu, phi, log_std, weights):
    """(d log pi / d mu per sample, (B, act_dim); sum_b w_b d log pi_b / d log_std, (F, act_dim)).

    The log_std gradient comes summed with per-sample ``weights`` (B,) (PPO's dloss/dlog pi),
    so that no (B, F, act_dim) array is made."""
    v = sde_variance(phi, log_std)
    dmu = (a - mu) / v
    z2 = (a - mu) ** 2 / v
    dlog_std = ((phi * phi).T @ (weights[:, None] * (z2 - 1.0) / v)) * np.exp(2.0 * log_std)
    return dmu, dlog_std


def sde_entropy(phi, log_std):
    """The mean over the batch of H(s) (a float): phi (B, F), log_std (F, act_dim)."""
    v = sde_variance(phi, log_std)
    return float(np.mean(0.5 * np.log(v).sum(axis=-1)) + 0.5 * (LOG_2PI + 1.0) * v.shape[1])


def sde_entropy_gradient(phi, log_std):
    """d (mean_b H(s_b)) / d log_std, shape (F, act_dim)."""
    v = sde_variance(phi, log_std)
    return ((phi * phi).T @ (1.0 / v)) / len(phi) * np.exp(2.0 * log_std)
