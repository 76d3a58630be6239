"""Exercise 10, imitation and curriculum: the cloning loss and its minibatches, GAIL's reward
and discriminator loss, and the curriculum's lesson switch.

The student writes, in the lecture's notation (pi_theta(s_t) the policy's action, a_t the
expert's, N pairs):

- ``bc_loss(pred, actions)`` = 1/(2N) sum_t ||pi(s_t) - a_t||^2 and
  ``bc_loss_gradient(pred, actions)`` = (pi(s_t) - a_t) / N (references
  :func:`tinyrl.agents.behavioural_cloning.bc_loss` and ``bc_loss_gradient``);
- ``bc_step(W, b, obs, actions, lr)``: one gradient step of a linear policy pi(s) = s W + b,
  graded against :func:`~tinyrl.agents.behavioural_cloning.bc_step` on a
  ``tinyrl.nn.MLP([n_features, act_dim])`` with SGD;
- ``bc_epoch(W, b, obs, actions, lr, batch_size, seed)``: one epoch over minibatches in the
  order ``np.random.default_rng(seed).permutation(N)`` (as ``tinyrl.nn.minibatches``, which
  :class:`~tinyrl.agents.BehaviouralCloning` uses), the last one smaller;
- ``gail_reward(D, strength)`` = strength * -log(1 - D) and
  ``discriminator_loss(z_expert, z_policy)`` -> (L_D, dL_D/dz_expert, dL_D/dz_policy)
  (references in :mod:`tinyrl.agents.gail`);
- ``lesson_schedule(measures, thresholds, min_lesson_length)``: the lesson after each
  episode end, as :class:`~tinyrl.agents.Curriculum` switches them (:func:`smooth` and
  :func:`next_lesson` of :mod:`tinyrl.agents.curriculum`).

The inputs make each named mistake show on every case: two action dimensions (so a mean
over elements is not the mean over pairs), strengths far from 1, different numbers of expert
and policy pairs, an epoch whose last minibatch is short, and a measure that touches a
threshold unsmoothed, rests between two, then jumps over the last.
"""

import numpy as np

from tinyrl.agents.behavioural_cloning import bc_loss, bc_loss_gradient, bc_step as library_bc_step
from tinyrl.agents.curriculum import next_lesson, smooth
from tinyrl.agents.gail import (
    discriminator_loss as library_discriminator_loss,
    discriminator_loss_gradient,
    gail_reward,
)
from tinyrl.grading.spec import Check, Exercise, Mistake
from tinyrl.nn import MLP, minibatches
from tinyrl.nn.optim import SGD


# -- the cloning loss ----------------------------------------------------------------------
def loss_inputs(rng):
    n = int(rng.integers(20, 40))
    actions = rng.uniform(-1.0, 1.0, size=(n, 2))  # (throttle, steering) of the expert
    return actions + rng.normal(0.0, 0.4, size=(n, 2)), actions


def _loss_no_half(pred, actions):
    return 2.0 * bc_loss(pred, actions)


def _loss_mean_over_elements(pred, actions):
    return bc_loss(pred, actions) / pred.shape[1]


def _loss_summed(pred, actions):
    return bc_loss(pred, actions) * len(pred)


def _gradient_sign(pred, actions):
    return -bc_loss_gradient(pred, actions)


def _gradient_not_divided(pred, actions):
    return pred - actions


def _gradient_mean_over_elements(pred, actions):
    return bc_loss_gradient(pred, actions) / pred.shape[1]


# -- one step and one epoch of a linear policy ---------------------------------------------
def step_inputs(rng):
    n, n_features = int(rng.integers(12, 24)), int(rng.integers(3, 6))
    obs = rng.normal(size=(n, n_features))
    actions = np.tanh(obs @ rng.normal(size=(n_features, 2)) + rng.normal(0.0, 0.1, (n, 2)))
    W, b = rng.normal(0.0, 0.5, size=(n_features, 2)), rng.normal(0.0, 0.5, size=2)
    return W, b, obs, actions, float(rng.uniform(0.05, 0.3))


def ref_bc_step(W, b, obs, actions, lr):
    """tinyrl's bc_step on a linear network pi(s) = s W + b with SGD(lr)."""
    net = MLP([W.shape[0], W.shape[1]], seed=0)
    net.set_parameters({"dense0.W": W, "dense0.b": b})
    loss = library_bc_step(net, SGD(lr=lr), obs, actions)
    params = net.parameters()
    return loss, params["dense0.W"].copy(), params["dense0.b"].copy()


def _plain_step(W, b, obs, actions, lr, sign=1.0, bias=True):
    pred = obs @ W + b
    g = bc_loss_gradient(pred, actions)
    new_b = b - sign * lr * g.sum(axis=0) if bias else b.copy()
    return bc_loss(pred, actions), W - sign * lr * obs.T @ g, new_b


def _step_ascent(W, b, obs, actions, lr):
    return _plain_step(W, b, obs, actions, lr, sign=-1.0)


def _step_bias_fixed(W, b, obs, actions, lr):
    return _plain_step(W, b, obs, actions, lr, bias=False)


def _step_loss_after(W, b, obs, actions, lr):
    _, W2, b2 = _plain_step(W, b, obs, actions, lr)
    return bc_loss(obs @ W2 + b2, actions), W2, b2


def epoch_inputs(rng):
    W, b, obs, actions, lr = step_inputs(rng)
    n = len(obs)
    batch_size = int(rng.integers(3, 6))
    if n % batch_size == 0:  # the last minibatch must be a short one
        n -= 1
    # a recording: consecutive frames are near-copies (a slowly turning road)
    t = np.arange(n)[:, None]
    obs = np.cos(t / 6.0 + rng.uniform(0, np.pi, size=(1, W.shape[0]))) + obs[:n] * 0.05
    return W, b, obs, actions[:n], lr, batch_size, int(rng.integers(1 << 30))


def _epoch(W, b, batches, lr):
    losses = []
    for xb, yb in batches:
        loss, W, b = _plain_step(W, b, xb, yb, lr)
        losses.append(loss)
    return W, b, float(np.mean(losses))


def ref_bc_epoch(W, b, obs, actions, lr, batch_size, seed):
    """Minibatches by tinyrl.nn.minibatches (rng.permutation(N)), each a library bc_step."""
    losses = []
    for xb, yb in minibatches(obs, actions, batch_size=batch_size, rng=np.random.default_rng(seed)):
        loss, W, b = ref_bc_step(W, b, xb, yb, lr)
        losses.append(loss)
    return W, b, float(np.mean(losses))


def _epoch_unshuffled(W, b, obs, actions, lr, batch_size, seed):
    batches = minibatches(obs, actions, batch_size=batch_size, shuffle=False)
    return _epoch(W, b, batches, lr)


def _epoch_mixed_pairs(W, b, obs, actions, lr, batch_size, seed):
    rng = np.random.default_rng(seed)
    obs, actions = obs[rng.permutation(len(obs))], actions[rng.permutation(len(obs))]
    batches = minibatches(obs, actions, batch_size=batch_size, shuffle=False)
    return _epoch(W, b, batches, lr)


def _epoch_drops_last(W, b, obs, actions, lr, batch_size, seed):
    batches = [
        (x, y)
        for x, y in minibatches(
            obs, actions, batch_size=batch_size, rng=np.random.default_rng(seed)
        )
        if len(x) == batch_size
    ]
    return _epoch(W, b, batches, lr)


# -- GAIL ----------------------------------------------------------------------------------
def reward_inputs(rng):
    T, num_envs = int(rng.integers(5, 9)), int(rng.integers(2, 4))
    D = rng.uniform(0.02, 0.98, size=(T, num_envs))  # the discriminator's P(expert)
    D[0, 0] = 0.0
    return D, float(rng.uniform(0.1, 0.6))


def _reward_sign_flipped(D, strength):
    return -gail_reward(D, strength)


def _reward_log_expert(D, strength):
    return strength * np.log(np.maximum(D, 1e-300))


def _reward_no_strength(D, strength):
    return gail_reward(D, 1.0)


def discriminator_inputs(rng):
    n_e = int(rng.integers(6, 12))
    n_p = n_e + int(rng.integers(3, 8))  # never as many policy pairs as expert pairs
    z_e = np.clip(rng.normal(1.0, 2.0, n_e), -15, 15)
    z_p = np.clip(rng.normal(-1.0, 2.0, n_p), -15, 15)
    return z_e, z_p


def ref_discriminator_loss(z_expert, z_policy):
    g_e, g_p = discriminator_loss_gradient(z_expert, z_policy)
    return library_discriminator_loss(z_expert, z_policy), g_e, g_p


def _labels_swapped(z_expert, z_policy):
    g_p, g_e = discriminator_loss_gradient(z_policy, z_expert)  # expert 0, policy 1
    return library_discriminator_loss(z_policy, z_expert), g_e, g_p


def _pooled_mean(z_expert, z_policy):
    n_e, n_p = len(z_expert), len(z_policy)
    loss, g_e, g_p = ref_discriminator_loss(z_expert, z_policy)
    pooled = (np.sum(np.logaddexp(0.0, -z_expert)) + np.sum(np.logaddexp(0.0, z_policy))) / (
        n_e + n_p
    )
    return pooled, g_e * n_e / (n_e + n_p), g_p * n_p / (n_e + n_p)


def _discriminator_ascent(z_expert, z_policy):
    loss, g_e, g_p = ref_discriminator_loss(z_expert, z_policy)
    return loss, -g_e, -g_p


# -- the curriculum ------------------------------------------------------------------------
def lesson_inputs(rng):
    """Four lessons (three thresholds) and a measure that rises slowly, touches the first
    threshold once unsmoothed (smoothed it stays below), stays between the first two
    thresholds for a while, then jumps above the last one (where min_lesson_length binds)."""
    t1 = float(rng.uniform(0.2, 0.3))
    t2 = t1 + float(rng.uniform(0.2, 0.25))
    t3 = t2 + float(rng.uniform(0.1, 0.2))
    min_len = int(rng.integers(3, 7))
    n_low, n_mid = int(rng.integers(10, 16)), int(rng.integers(min_len + 3, 2 * min_len + 3))
    n_high = int(rng.integers(3 * min_len, 4 * min_len))
    low = np.linspace(0.0, t1 - 0.12, n_low) + rng.uniform(-0.02, 0.02, n_low)
    touch = t1 + float(rng.uniform(0.003, 0.012))  # raw above t1, smoothed below
    back = t1 - float(rng.uniform(0.1, 0.15))
    mid = rng.uniform(t1 + 0.06, t2 - 0.06, n_mid)  # lesson 1 until the jump
    high = t3 + rng.uniform(0.15, 0.3, n_high)
    measures = np.concatenate([low, [back, touch, back], mid, high])
    return measures, (t1, t2, t3), min_len


def ref_lesson_schedule(measures, thresholds, min_lesson_length):
    """The lesson after each episode end, as Curriculum.step takes them."""
    lesson, smoothed, episodes, out = 0, 0.0, 0, []
    for m in measures:
        smoothed = smooth(smoothed, m)
        episodes += 1
        new = next_lesson(lesson, smoothed, thresholds, episodes, min_lesson_length)
        if new != lesson:
            lesson, episodes = new, 0
        out.append(lesson)
    return np.array(out)


def _schedule(
    measures, thresholds, min_len, *, smoothing=True, reset=True, skip=False, late=0, pick=None
):
    lesson, smoothed, episodes, out = 0, 0.0, 0, []
    for m in measures:
        smoothed = 0.25 * smoothed + 0.75 * m if smoothing else m
        episodes += 1
        if lesson < len(thresholds) and episodes >= min_len + late:
            while (
                lesson < len(thresholds) and smoothed > thresholds[lesson if pick is None else pick]
            ):
                lesson += 1
                episodes = 0 if reset else episodes
                if not skip:
                    break
        out.append(lesson)
    return np.array(out)


def _unsmoothed(measures, thresholds, min_len):
    return _schedule(measures, thresholds, min_len, smoothing=False)


def _count_not_reset(measures, thresholds, min_len):
    return _schedule(measures, thresholds, min_len, reset=False)


def _skips_lessons(measures, thresholds, min_len):
    return _schedule(measures, thresholds, min_len, skip=True)


def _one_episode_late(measures, thresholds, min_len):
    return _schedule(measures, thresholds, min_len, late=1)


def _first_threshold(measures, thresholds, min_len):
    return _schedule(measures, thresholds, min_len, pick=0)


def _last_threshold(measures, thresholds, min_len):
    return _schedule(measures, thresholds, min_len, pick=-1)


EXERCISE = Exercise(
    id="10",
    title="Imitation and curriculum: cloning, GAIL's reward and the lesson switch",
    references=("tinyrl.agents", "tinyrl.nn"),  # NumPy only: tinyrl.nn.minibatches shuffles
    checks=(
        Check(
            "bc_loss",
            "bc_loss",
            1,
            loss_inputs,
            bc_loss,
            description="L = 1/(2N) sum_t ||pi(s_t) - a_t||^2",
            mistakes=(
                Mistake(
                    "loss_no_half",
                    "your loss is twice L: the lecture's quadratic cost has a 1/2, "
                    "L = 1/(2N) sum_t ||pi(s_t) - a_t||^2",
                    _loss_no_half,
                ),
                Mistake(
                    "loss_mean_over_elements",
                    "your loss averages over every number (N x act_dim), not over the N "
                    "pairs: sum the squares of each pair's action error, then divide by 2N",
                    _loss_mean_over_elements,
                ),
                Mistake(
                    "loss_summed",
                    "your loss is summed over the pairs, not averaged: divide by N "
                    "(the batch size must not change the scale of the loss)",
                    _loss_summed,
                ),
            ),
        ),
        Check(
            "bc_loss_gradient",
            "bc_loss_gradient",
            1,
            loss_inputs,
            bc_loss_gradient,
            description="dL/d pi(s_t) = (pi(s_t) - a_t) / N",
            mistakes=(
                Mistake(
                    "gradient_sign",
                    "your gradient has the wrong sign: dL/d pi(s_t) = (pi(s_t) - a_t) / N, "
                    "the prediction minus the expert's action",
                    _gradient_sign,
                ),
                Mistake(
                    "gradient_not_divided",
                    "your gradient is not divided by N: L averages over the N pairs, so "
                    "dL/d pi(s_t) = (pi(s_t) - a_t) / N",
                    _gradient_not_divided,
                ),
                Mistake(
                    "gradient_mean_over_elements",
                    "your gradient divides by N x act_dim: L averages over the N pairs "
                    "only, so dL/d pi(s_t) = (pi(s_t) - a_t) / N",
                    _gradient_mean_over_elements,
                ),
            ),
        ),
        Check(
            "bc_step",
            "bc_step",
            2,
            step_inputs,
            ref_bc_step,
            description="one gradient step of a linear policy s W + b; the loss before it",
            mistakes=(
                Mistake(
                    "step_ascent",
                    "your step goes uphill: gradient descent subtracts, "
                    "W <- W - lr dL/dW and b <- b - lr dL/db",
                    _step_ascent,
                ),
                Mistake(
                    "step_bias_fixed",
                    "your step leaves b unchanged: dL/db = sum_t dL/d pi(s_t), and b takes "
                    "a step too",
                    _step_bias_fixed,
                ),
                Mistake(
                    "step_loss_after",
                    "your step returns the loss after the update; return L of the "
                    "minibatch before it (the one its gradient belongs to)",
                    _step_loss_after,
                ),
            ),
        ),
        Check(
            "bc_epoch",
            "bc_epoch",
            2,
            epoch_inputs,
            ref_bc_epoch,
            description="one epoch over shuffled minibatches of the recording",
            mistakes=(
                Mistake(
                    "unshuffled_frames",
                    "your minibatches are consecutive frames of the recording, in "
                    "order: a minibatch is then one stretch of road, nearly one picture "
                    "repeated, and its gradient is biased; visit the pairs in the order "
                    "np.random.default_rng(seed).permutation(N)",
                    _epoch_unshuffled,
                ),
                Mistake(
                    "mixed_pairs",
                    "your observations and actions are shuffled by two different "
                    "permutations, so a minibatch pairs an observation with another "
                    "frame's action; index both with the same order",
                    _epoch_mixed_pairs,
                ),
                Mistake(
                    "drops_last_batch",
                    "your epoch leaves out the last, shorter minibatch: its pairs are "
                    "never learnt from; the epoch covers all N pairs",
                    _epoch_drops_last,
                ),
            ),
        ),
        Check(
            "gail_reward",
            "gail_reward",
            1,
            reward_inputs,
            gail_reward,
            description="r_GAIL = strength * -log(1 - D)",
            mistakes=(
                Mistake(
                    "reward_sign_flipped",
                    "your GAIL reward has the wrong sign: strength * -log(1 - D) is >= 0 "
                    "and grows as D, the probability that the pair is the expert's, "
                    "grows; yours punishes the car for driving like the expert",
                    _reward_sign_flipped,
                ),
                Mistake(
                    "reward_log_expert",
                    "your reward is strength * log D, which is <= 0: every step costs, so "
                    "the car is paid to crash early and end its episode; use "
                    "strength * -log(1 - D)",
                    _reward_log_expert,
                ),
                Mistake(
                    "reward_no_strength",
                    "your reward is not scaled by the strength (0.2 in the thesis): "
                    "r_GAIL = strength * -log(1 - D)",
                    _reward_no_strength,
                ),
            ),
        ),
        Check(
            "discriminator_loss",
            "discriminator_loss",
            2,
            discriminator_inputs,
            ref_discriminator_loss,
            description="L_D with expert label 1, policy label 0, and dL_D/dz of each side",
            mistakes=(
                Mistake(
                    "labels_swapped",
                    "your discriminator is trained on the wrong labels: expert pairs "
                    "must get label 1 (the term -log D) and the policy's label 0 "
                    "(-log(1 - D)); with them swapped D learns P(policy) and the reward "
                    "-log(1 - D) pays the car for *not* driving like the expert",
                    _labels_swapped,
                ),
                Mistake(
                    "pooled_mean",
                    "your loss averages over all pairs together; L_D takes the mean over "
                    "the expert pairs plus the mean over the policy pairs (there are not "
                    "as many of each), and so do the gradients: (D - 1)/n_E and D/n_pi",
                    _pooled_mean,
                ),
                Mistake(
                    "discriminator_gradient_sign",
                    "your gradients have the wrong sign: dL_D/dz = (D - 1)/n_E on the "
                    "expert pairs (negative: raise their logits) and D/n_pi on the policy "
                    "pairs",
                    _discriminator_ascent,
                ),
            ),
        ),
        Check(
            "lesson_schedule",
            "lesson_schedule",
            2,
            lesson_inputs,
            ref_lesson_schedule,
            description="the lesson after each episode end: smoothed measure, thresholds, "
            "min_lesson_length",
            mistakes=(
                Mistake(
                    "unsmoothed",
                    "your lessons switch on the raw measure: the switch compares the "
                    "smoothed measure m~_i = 0.25 m~_(i-1) + 0.75 m_i (m~_0 = 0) with the "
                    "threshold, so a single episode just above it does not move the car on",
                    _unsmoothed,
                ),
                Mistake(
                    "count_not_reset",
                    "your episode count is not reset when a lesson begins: "
                    "min_lesson_length counts the episodes finished in the current lesson",
                    _count_not_reset,
                ),
                Mistake(
                    "skips_lessons",
                    "your curriculum skips a lesson: at most one lesson change per episode "
                    "end, and the new lesson must then last min_lesson_length episodes",
                    _skips_lessons,
                ),
                Mistake(
                    "one_episode_late",
                    "your lessons change one episode late: a lesson may end at the episode "
                    "end that completes its min_lesson_length-th episode (count the episode, "
                    "then compare)",
                    _one_episode_late,
                ),
                Mistake(
                    "wrong_threshold",
                    "your lessons are compared with the wrong threshold: lesson L ends "
                    "when the smoothed measure passes thresholds[L], its own (the first "
                    "threshold ends lesson 0, the second lesson 1, ...)",
                    _first_threshold,
                    also=(_last_threshold,),
                ),
            ),
        ),
    ),
)
