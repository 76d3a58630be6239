"""Exercise 07, policy gradients from pixels: sampling, returns, the gradient, the update.

The student writes ``sample_moves(pi, seed)`` (one move per row of pi, drawn with
``np.random.default_rng(seed)``), ``discounted_returns(rewards, gamma)`` (restarted at every
point), ``policy_gradient(logits, actions, returns)`` (dloss/dlogits of
``loss = -sum_t G_t log pi(a_t | s_t)``: ``(pi - onehot(a_t)) G_t``) and
``reinforce_update(net, obs, actions, rewards, gamma, lr)`` (returns, normalised, gradient,
backprop through a :class:`tinyrl.nn.MLP`, one SGD step). The references are the plain
functions of :mod:`tinyrl.agents.reinforce` (students legitimately call ``tinyrl.nn``, so only
``tinyrl.agents`` counts as handing in tinyrl's answer).
"""

import numpy as np

from tinyrl.agents.reinforce import (
    discounted_returns,
    normalise_returns,
    policy_gradient_loss,
    sample_actions,
    softmax,
)
from tinyrl.grading.spec import Check, Exercise, Mistake


# -- sampling ------------------------------------------------------------------------------
def sample_frequencies(f, pi_row, n, seed):
    """Call ``f`` on n copies of one distribution; return the moves' shape and frequencies."""
    pi = np.tile(np.asarray(pi_row, dtype=float), (int(n), 1))
    moves = np.asarray(f(pi, int(seed)))
    counts = np.bincount(moves.astype(int).ravel(), minlength=len(pi_row))[: len(pi_row)]
    return np.array(moves.shape), counts / max(moves.size, 1)


def sample_inputs(rng):
    pi = rng.dirichlet(np.ones(3))
    pi[np.argmax(pi)] = max(pi.max(), 0.45)
    return pi / pi.sum(), 4000, int(rng.integers(2**31))


def ref_sample(pi, seed):
    return sample_actions(pi, np.random.default_rng(seed))


def _argmax(pi, seed):
    return pi.argmax(axis=1)


def frequencies_like(output, expected):
    """Same shape; each move's frequency within 0.04 of pi (4000 draws: ~5 standard errors)."""
    shape, freq = output
    if tuple(np.asarray(shape)) != tuple(expected[0]):
        return (
            f"sample_moves returned shape {tuple(np.asarray(shape))}; expected {tuple(expected[0])}"
        )
    if np.max(np.abs(np.asarray(freq) - expected[1])) > 0.04:
        return (
            f"the moves came out with frequencies {np.round(freq, 3).tolist()}; sampled from "
            f"pi they come out about {np.round(expected[1], 3).tolist()}"
        )
    return None


ARGMAX = Mistake(
    "argmax",
    "you take the most likely move (argmax) instead of sampling it from pi: the "
    "agent never tries the other moves, so it can never learn that they are better",
    _argmax,
)


# -- discounted returns with restarts ------------------------------------------------------
def returns_inputs(rng):
    T = int(rng.integers(12, 20))
    rewards = np.zeros(T)
    points = rng.choice(np.arange(2, T - 2), size=3, replace=False)
    rewards[points] = rng.choice([-1.0, 1.0], size=3)
    rewards[points[0]] = 1.0
    return rewards, float(rng.uniform(0.8, 0.99))


def ref_returns(rewards, gamma):
    return discounted_returns(rewards, gamma, restart=True)


def _no_restart(rewards, gamma):
    return discounted_returns(rewards, gamma, restart=False)


NO_RESTART = Mistake(
    "no_restart",
    "your returns do not restart at a point: in Pong a point ends a rally, so "
    "the discounted sum must start again from 0 after every nonzero reward (G_t = r_t there)",
    _no_restart,
)


# -- the loss gradient ---------------------------------------------------------------------
def gradient_inputs(rng):
    T = int(rng.integers(5, 10))
    return rng.normal(size=(T, 3)), rng.integers(0, 3, T), rng.normal(size=T)


def ref_gradient(logits, actions, returns):
    return policy_gradient_loss(logits, actions, returns)[1]


def _flipped(logits, actions, returns):
    return -ref_gradient(logits, actions, returns)


def _supervised(logits, actions, returns):
    onehot = np.eye(logits.shape[1])[actions]
    return softmax(logits) - onehot


SIGN_FLIPPED = Mistake(
    "sign_flipped",
    "the sign of your loss is flipped: descending on it makes moves with "
    "negative return more likely; loss = -sum_t G_t log pi(a_t | s_t), gradient (pi - "
    "onehot(a_t)) G_t",
    _flipped,
)
SUPERVISED = Mistake(
    "supervised_label",
    "your gradient treats the sampled move as the label of a supervised "
    "net (pi - onehot(a_t)) without its return: every sampled move is made more likely, "
    "good or bad; multiply each row by G_t",
    _supervised,
)


# -- the update ----------------------------------------------------------------------------
def update_step(f, sizes, seed, obs, actions, rewards, gamma, lr):
    """One call of the update on a seeded tinyrl MLP; returns its weights, flattened."""
    from tinyrl.nn import MLP

    net = MLP([int(s) for s in sizes], activation="relu", seed=int(seed))
    f(net, obs, actions, rewards, gamma, lr)
    return np.concatenate([p.ravel() for p in net.parameters().values()])


def update_inputs(rng):
    d, h, T = int(rng.integers(4, 7)), int(rng.integers(5, 9)), 16
    rewards, gamma = returns_inputs(np.random.default_rng(int(rng.integers(2**31))))
    rewards = np.resize(rewards, T)
    rewards[[3, 9, 14]] = (1.0, -1.0, -1.0)
    rewards[T - 1] = 1.0
    return (
        (d, h, 3),
        int(rng.integers(2**31)),
        rng.normal(size=(T, d)),
        rng.integers(0, 3, T),
        rewards,
        gamma,
        float(rng.uniform(0.05, 0.2)),
    )


def _update(
    net,
    obs,
    actions,
    rewards,
    gamma,
    lr,
    *,
    returns=ref_returns,
    normalise=True,
    gradient=ref_gradient,
):
    G = returns(rewards, gamma)  # (T,)
    if normalise:
        G = normalise_returns(G)
    net.backward(gradient(net.forward(obs), actions, G), input_grad=False)
    for name, p in net.parameters().items():  # one SGD step
        p -= lr * net.gradients()[name]


def ref_update(net, obs, actions, rewards, gamma, lr):
    _update(net, obs, actions, rewards, gamma, lr)


def _update_no_normalisation(net, obs, actions, rewards, gamma, lr):
    _update(net, obs, actions, rewards, gamma, lr, normalise=False)


def _update_no_restart(net, obs, actions, rewards, gamma, lr):
    _update(net, obs, actions, rewards, gamma, lr, returns=_no_restart)


def _update_flipped(net, obs, actions, rewards, gamma, lr):
    _update(net, obs, actions, rewards, gamma, lr, gradient=_flipped)


def _update_supervised(net, obs, actions, rewards, gamma, lr):
    _update(net, obs, actions, rewards, gamma, lr, gradient=_supervised)


EXERCISE = Exercise(
    id="07",
    title="Policy gradients from pixels: sampling, returns with restarts, the REINFORCE update",
    references=("tinyrl.agents",),
    checks=(
        Check(
            "sample_moves",
            "sample_moves",
            1,
            sample_inputs,
            ref_sample,
            description="a_t ~ pi(. | s_t): each move drawn with its probability",
            call=sample_frequencies,
            compare=frequencies_like,
            mistakes=(ARGMAX,),
        ),
        Check(
            "discounted_returns",
            "discounted_returns",
            2,
            returns_inputs,
            ref_returns,
            description="G_t = r_t + gamma G_{t+1}, restarted (G_t = r_t) at every point",
            mistakes=(NO_RESTART,),
        ),
        Check(
            "policy_gradient",
            "policy_gradient",
            2,
            gradient_inputs,
            ref_gradient,
            description="dloss/dlogits = (pi - onehot(a_t)) G_t",
            mistakes=(SIGN_FLIPPED, SUPERVISED),
        ),
        Check(
            "reinforce_update",
            "reinforce_update",
            3,
            update_inputs,
            ref_update,
            description="returns with restarts, normalised, gradient, backprop, one SGD step",
            call=update_step,
            mistakes=(
                Mistake(
                    "no_normalisation",
                    "your update does not normalise the "
                    "returns over the batch (G - mean) / std: without it every "
                    "move of a lost game is pushed down and the steps are badly "
                    "scaled",
                    _update_no_normalisation,
                ),
                Mistake("no_restart", NO_RESTART.message, _update_no_restart),
                Mistake("sign_flipped", SIGN_FLIPPED.message, _update_flipped),
                Mistake("supervised_label", SUPERVISED.message, _update_supervised),
            ),
        ),
    ),
)
