"""What a training run records: :class:`History`, :class:`Evaluation`, :class:`EpisodeEnd`.

:func:`tinyrl.agents.train` fills a :class:`History` episode by episode and hands an
:class:`EpisodeEnd` to every callback; :func:`tinyrl.agents.evaluate` returns an
:class:`Evaluation`. Plots read them (``tinyrl.plot.plot_learning_curves``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = ["History", "Evaluation", "EpisodeEnd"]


@dataclass(frozen=True)
class Evaluation:
    """The result of :func:`evaluate`: one return and one length per episode."""

    returns: np.ndarray  # (n_episodes,) undiscounted return of each episode
    lengths: np.ndarray  # (n_episodes,) steps in each episode

    @property
    def mean(self) -> float:
        """Mean return over the episodes."""
        return float(self.returns.mean())

    @property
    def std(self) -> float:
        """Standard deviation of the return over the episodes."""
        return float(self.returns.std())


class History:
    """What :func:`train` records, one entry per finished episode.

    Every attribute is a fresh ndarray, also while training runs (inside a callback).

    Attributes
    ----------
    returns : ndarray of shape (episodes,)
        Undiscounted return of each episode.
    lengths : ndarray of shape (episodes,)
        Number of steps of each episode.
    epsilon : ndarray of shape (episodes,)
        ``agent.epsilon`` at the start of each episode (NaN for an agent without one).
    metrics : dict of str to ndarray of shape (episodes,)
        Per-episode mean of every scalar ``agent.observe`` returned (``"td_error"``,
        ``"loss"``, ...); NaN for an episode in which the agent did not report it.
    eval_steps, eval_returns, eval_stds : ndarray of shape (evaluations,)
        Total training steps at each periodic evaluation, and the mean and standard
        deviation of the evaluation returns there.
    total_steps : int
        Environment steps taken, including those of an unfinished last episode.
    wall_time : float
        Seconds spent in ``train``.
    """

    def __init__(self):
        self._episodes: dict[str, list] = {"returns": [], "lengths": [], "epsilon": []}
        self._metrics: dict[str, list] = {}
        self._evals: dict[str, list] = {"eval_steps": [], "eval_returns": [], "eval_stds": []}
        self.total_steps = 0
        self.wall_time = 0.0

    returns = property(lambda self: np.array(self._episodes["returns"], dtype=np.float64))
    lengths = property(lambda self: np.array(self._episodes["lengths"], dtype=np.int64))
    epsilon = property(lambda self: np.array(self._episodes["epsilon"], dtype=np.float64))
    eval_steps = property(lambda self: np.array(self._evals["eval_steps"], dtype=np.int64))
    eval_returns = property(lambda self: np.array(self._evals["eval_returns"], dtype=np.float64))
    eval_stds = property(lambda self: np.array(self._evals["eval_stds"], dtype=np.float64))

    @property
    def metrics(self) -> dict[str, np.ndarray]:
        return {k: np.array(v, dtype=np.float64) for k, v in self._metrics.items()}

    @property
    def td_error(self) -> np.ndarray:
        """Per-episode mean of the agent's ``"td_error"`` (all NaN if it reports none)."""
        return self.metrics.get("td_error", np.full(self.episodes, np.nan))

    @property
    def episodes(self) -> int:
        """Number of finished episodes."""
        return len(self._episodes["returns"])

    def recent_return(self, n: int = 100) -> float:
        """Mean return of the last ``n`` finished episodes (NaN before the first)."""
        last = self._episodes["returns"][-n:]
        return float(np.mean(last)) if last else math.nan

    def __repr__(self):
        return (
            f"History(episodes={self.episodes}, total_steps={self.total_steps}, "
            f"recent_return={self.recent_return():.4g}, metrics={sorted(self._metrics)}, "
            f"evaluations={len(self._evals['eval_steps'])}, wall_time={self.wall_time:.3g}s)"
        )

    def _add_episode(self, ret: float, length: int, epsilon: float, means: dict[str, float]):
        n = self.episodes
        for key in means.keys() - self._metrics.keys():
            self._metrics[key] = [math.nan] * n  # a scalar first reported in this episode
        for key, values in self._metrics.items():
            values.append(means.get(key, math.nan))
        self._episodes["returns"].append(ret)
        self._episodes["lengths"].append(length)
        self._episodes["epsilon"].append(epsilon)

    def _add_evaluation(self, step: int, result: Evaluation):
        self._evals["eval_steps"].append(step)
        self._evals["eval_returns"].append(result.mean)
        self._evals["eval_stds"].append(result.std)


@dataclass(frozen=True)
class EpisodeEnd:
    """What a callback of :func:`train` receives after each finished episode.

    A callback is any ``callback(event: EpisodeEnd)``; if it returns ``True``, training
    stops after this episode (e.g. once ``event.history.recent_return(100) >= 195``).
    """

    episode: int  # index of the episode that just ended, from 0
    episode_return: float
    length: int
    total_steps: int  # environment steps so far
    history: History  # everything recorded so far, this episode included
    agent: Any
    env: Any
