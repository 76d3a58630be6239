"""The lecture's DeepTraffic score: the median over 10 runs of the average speed in ~30 minutes.

"We run the agent ten runs, about 30 simulated minutes of game each and take the median speed
of the ten runs. That's the score." :func:`evaluate_highway` runs the ``runs`` roads side by
side in one :class:`~tinyrl.envs.highway_vector.VectorHighway` (3,600 steps of 0.5 s for 30
minutes), so the whole evaluation takes seconds. The baselines are policies too:

>>> score = evaluate_highway(always(SPEED_UP), runs=3, minutes=1, seed=0)
>>> score.speeds.shape, bool(score.median < 80.0)        # the safety system slows it down
((3,), True)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tinyrl._checks import ArgumentTypeError, check_index, check_int, check_number, fail
from tinyrl.envs.highway import DT, SPEED_UP, STAY
from tinyrl.envs.highway_vector import VectorHighway

__all__ = [
    "HighwayScore",
    "protocol_score",
    "evaluate_highway",
    "always",
    "random_policy",
    "SPEED_UP",
    "STAY",
]


def protocol_score(speeds):
    """The lecture's score of ``speeds`` (runs, steps), the red car's speed (mph) at every
    step of every run: each run's average speed, and their median.

    Returns ``(median, averages)``: a float and an ndarray of shape (runs,).
    """
    averages = np.asarray(speeds, dtype=np.float64).mean(axis=1)  # (runs,)
    return float(np.median(averages)), averages


@dataclass
class HighwayScore:
    """What :func:`evaluate_highway` returns.

    Attributes
    ----------
    median : float
        The score: the median of ``speeds`` (mph).
    speeds : ndarray of shape (runs,)
        Each run's average speed (mph): the mean of the red car's speed over its steps.
    minutes : float
        Simulated minutes per run.
    """

    median: float
    speeds: np.ndarray
    minutes: float

    def __repr__(self):
        return (
            f"HighwayScore(median={self.median:.2f} mph, runs={len(self.speeds)}, "
            f"min={self.speeds.min():.2f}, max={self.speeds.max():.2f}, minutes={self.minutes:g})"
        )


def _batch_policy(policy):
    """obs (runs, n) -> actions (runs,): a DQN's argmax Q, an agent's act, or a callable."""
    if hasattr(policy, "q_values"):
        return lambda obs: np.asarray(policy.q_values(obs)).argmax(axis=1)
    if hasattr(policy, "act"):
        return lambda obs: np.array([policy.act(o, explore=False) for o in obs])
    if callable(policy):
        return policy
    fail(
        "policy",
        "an agent or a callable obs (runs, n) -> actions (runs,)",
        policy,
        error=ArgumentTypeError,
    )


def evaluate_highway(policy, runs=10, minutes=30, seed=0, **env_options) -> HighwayScore:
    """Score a policy by the lecture's protocol: the median of ``runs`` average speeds.

    Parameters
    ----------
    policy : agent or callable
        A DQN (its greedy ``q_values`` argmax, all roads in one forward pass), an agent with
        ``act(obs, explore=False)``, or a callable mapping the observations of all runs,
        (runs, n_features), to their actions, (runs,) ints in 0..4.
    runs : int >= 1, default 10
    minutes : float > 0, default 30
        Simulated minutes per run (``minutes * 60 / 0.5`` steps).
    seed : int >= 0
        Run i is the road of ``Highway().reset(seed=seed + i)``.
    **env_options
        :class:`~tinyrl.envs.highway.Highway`'s options: those the policy was trained with.

    Returns
    -------
    HighwayScore
    """
    runs = check_int("runs", runs, low=1)
    minutes = check_number("minutes", minutes, low=0, low_open=True)
    seed = check_int("seed", seed, low=0)
    act = _batch_policy(policy)
    envs = VectorHighway(runs, **env_options)
    obs, _ = envs.reset(seed=seed)
    steps = max(1, round(minutes * 60 / DT))
    speeds = np.zeros((runs, steps))
    for t in range(steps):
        actions = np.asarray(act(obs))
        if actions.shape != (runs,):
            fail("policy", f"actions of shape ({runs},)", f"shape {actions.shape}")
        obs, _, _, _, info = envs.step(actions.astype(np.int64))
        speeds[:, t] = info["speed"]
    median, averages = protocol_score(speeds)
    return HighwayScore(median, averages, float(minutes))


def always(action):
    """The baseline that always takes ``action`` (``STAY``, ``SPEED_UP``, ...): an int for one
    observation (n_features,), an array (runs,) for a batch (runs, n_features)."""
    action = check_index("action", action, 5)
    return lambda obs: action if np.ndim(obs) == 1 else np.full(len(obs), action)


def random_policy(seed=0):
    """The baseline that picks each of the five actions uniformly at random (one observation
    or a batch, as :func:`always`)."""
    rng = np.random.default_rng(check_int("seed", seed, low=0))
    return lambda obs: int(rng.integers(5)) if np.ndim(obs) == 1 else rng.integers(0, 5, len(obs))
