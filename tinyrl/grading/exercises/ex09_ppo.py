"""Exercise 09, PPO: GAE, the clipped surrogate L^CLIP, its gradient, the policy loss.

The student writes ``gae(rewards, values, next_values, terminated, truncated, gamma, lam)``,
``clipped_surrogate(ratio, A, epsilon)`` (the thesis's equation 23),
``clipped_surrogate_gradient(ratio, A, epsilon)`` (dL^CLIP/dr) and
``ppo_policy_loss(logp, old_logp, A, epsilon)`` (the minibatch loss -mean L^CLIP with the
advantages standardised, and its gradient with respect to log pi). The references are the
plain functions of :mod:`tinyrl.agents.ppo`.

The inputs are chosen so that every named mistake shows: rollouts of two copies with both
kinds of episode end and gamma far from lambda; ratios on both sides of the clip range for
both signs of A; advantages with a mean far from 0 and a spread far from 1.
"""

import numpy as np

from tinyrl.agents.ppo import (
    clipped_surrogate,
    clipped_surrogate_gradient,
    gae,
    normalize_advantages,
)
from tinyrl.grading.spec import Check, Exercise, Mistake


# -- GAE -----------------------------------------------------------------------------------
def gae_inputs(rng):
    T, N = int(rng.integers(12, 20)), 2
    rewards, values, next_values = rng.normal(size=(3, T, N))
    terminated = rng.random((T, N)) < 0.15
    truncated = (rng.random((T, N)) < 0.15) & ~terminated
    terminated[2, 0], truncated[5, 1] = True, True
    truncated[2, 0], terminated[5, 1] = False, False
    return (
        rewards,
        values,
        next_values,
        terminated,
        truncated,
        float(rng.uniform(0.9, 0.99)),
        float(rng.uniform(0.5, 0.8)),
    )


def _gae_bootstraps_terminated(r, v, v_next, terminated, truncated, gamma, lam):
    return gae(r, v, v_next, np.zeros_like(terminated), terminated | truncated, gamma, lam)


def _gae_swapped(r, v, v_next, terminated, truncated, gamma, lam):
    return gae(r, v, v_next, terminated, truncated, lam, gamma)


def _gae_trace_through_ends(r, v, v_next, terminated, truncated, gamma, lam):
    delta = r + gamma * ~terminated * v_next - v
    return gae(
        delta,
        np.zeros_like(v),
        np.zeros_like(v),
        np.zeros_like(terminated),
        np.zeros_like(truncated),
        gamma,
        lam,
    )


# -- the clipped surrogate -----------------------------------------------------------------
def surrogate_inputs(rng):
    n = 24
    ratio = np.concatenate(
        [
            rng.uniform(0.3, 0.75, 6),
            rng.uniform(0.85, 1.15, 6),
            rng.uniform(1.25, 2.0, 6),
            rng.uniform(0.3, 2.0, 6),
        ]
    )
    A = np.where(np.arange(n) % 2 == 0, 1.0, -1.0) * rng.uniform(0.5, 3.0, n)  # both signs
    return ratio, A, float(rng.uniform(0.15, 0.25))


def _clip_advantage(ratio, A, epsilon):
    return np.minimum(ratio * A, ratio * np.clip(A, 1 - epsilon, 1 + epsilon))


def _max_instead_of_min(ratio, A, epsilon):
    return np.maximum(ratio * A, np.clip(ratio, 1 - epsilon, 1 + epsilon) * A)


def _gradient_any_clip(ratio, A, epsilon):
    return np.where((ratio > 1 - epsilon) & (ratio < 1 + epsilon), A, 0.0)


# -- the policy loss -----------------------------------------------------------------------
def loss_inputs(rng):
    b = 32
    old_logp = rng.normal(-1.0, 0.5, b)
    logp = old_logp + rng.normal(0.0, 0.3, b)
    A = rng.normal(3.0, 4.0, b)  # mean far from 0, spread far from 1
    return logp, old_logp, A, float(rng.uniform(0.15, 0.25))


def ref_policy_loss(logp, old_logp, A, epsilon):
    ratio = np.exp(logp - old_logp)  # r = pi / pi_old
    A = normalize_advantages(A)
    loss = -float(clipped_surrogate(ratio, A, epsilon).mean())
    grad = -clipped_surrogate_gradient(ratio, A, epsilon) * ratio / len(A)  # dr/dlogp = r
    return loss, grad


def _not_normalised(logp, old_logp, A, epsilon):
    ratio = np.exp(logp - old_logp)
    return (
        -float(clipped_surrogate(ratio, A, epsilon).mean()),
        -clipped_surrogate_gradient(ratio, A, epsilon) * ratio / len(A),
    )


EXERCISE = Exercise(
    id="09",
    title="PPO: GAE, the clipped surrogate objective and its gradient",
    references=("tinyrl.agents",),
    checks=(
        Check(
            "gae",
            "gae",
            3,
            gae_inputs,
            gae,
            description="GAE(gamma, lambda) over a vector rollout, terminated vs truncated",
            mistakes=(
                Mistake(
                    "gae_bootstraps_terminated",
                    "your GAE bootstraps through "
                    "`terminated`: when s' is terminal, delta_t = r_t - V(s_t) (s' is "
                    "worth 0); only a truncated step bootstraps from V(s')",
                    _gae_bootstraps_terminated,
                ),
                Mistake(
                    "lambda_gamma_swapped",
                    "lambda and gamma are swapped: delta_t "
                    "discounts V(s_{t+1}) by gamma; lambda only weighs the trace "
                    "(A_t = delta_t + gamma lambda A_{t+1})",
                    _gae_swapped,
                ),
                Mistake(
                    "trace_through_episode_ends",
                    "your trace runs on across episode "
                    "ends: A_{t+1} belongs to the next episode when step t was "
                    "terminated or truncated, so it must not be added",
                    _gae_trace_through_ends,
                ),
            ),
        ),
        Check(
            "clipped_surrogate",
            "clipped_surrogate",
            2,
            surrogate_inputs,
            clipped_surrogate,
            description="L^CLIP = min(r A, clip(r, 1 - eps, 1 + eps) A), equation (23)",
            mistakes=(
                Mistake(
                    "clip_advantage",
                    "you clipped the advantage instead of the ratio: "
                    "the clip is clip(r, 1 - eps, 1 + eps), then times A",
                    _clip_advantage,
                ),
                Mistake(
                    "min_max_confused",
                    "min and max are confused: L^CLIP takes the "
                    "min of the two terms (a pessimistic bound), so the objective "
                    "never rewards moving the ratio past 1 +- eps",
                    _max_instead_of_min,
                ),
            ),
        ),
        Check(
            "clipped_surrogate_gradient",
            "clipped_surrogate_gradient",
            2,
            surrogate_inputs,
            clipped_surrogate_gradient,
            description="dL/dr = A, or 0 where r is clipped in the direction of A",
            mistakes=(
                Mistake(
                    "gradient_zero_outside_range",
                    "your gradient is 0 whenever r is "
                    "outside [1 - eps, 1 + eps]; it is 0 only on the side the advantage "
                    "pushes towards (r > 1 + eps for A > 0, r < 1 - eps for A < 0)",
                    _gradient_any_clip,
                ),
            ),
        ),
        Check(
            "ppo_policy_loss",
            "ppo_policy_loss",
            2,
            loss_inputs,
            ref_policy_loss,
            description="-mean L^CLIP of standardised advantages, and d loss / d log pi",
            mistakes=(
                Mistake(
                    "advantage_not_normalised",
                    "the advantages are not normalised: "
                    "standardise them over the minibatch, (A - mean) / (std + 1e-8), "
                    "before the surrogate",
                    _not_normalised,
                ),
            ),
        ),
    ),
)
