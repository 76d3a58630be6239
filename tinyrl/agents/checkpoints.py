"""Keep the best network seen during training, judged by a score on held-out starts.

DQN's greedy policy does not improve monotonically: on ``Highway-v0`` one seed scored 69.1 mph
after 100,000 steps and 63.5 after 150,000. :class:`KeepBest` is a callback of
:func:`~tinyrl.agents.train` (and :func:`~tinyrl.agents.train_vector`): every ``every``
environment steps from ``start`` on, it scores the agent with ``score(agent)`` and keeps a copy
of what it acts with (its network(s); for PPO also its log sigma and observation statistics)
when the score is the best so far; :meth:`KeepBest.restore` puts that copy back after
training. The score must use starts that the final evaluation does not (validation
roads, not test roads), or the reported result is selected on the data it is measured on.

>>> from tinyrl.envs import make
>>> from tinyrl.agents import DQN, train
>>> env = make("CartPole-v1")
>>> agent = DQN(env.observation_space, env.action_space, hidden=(16,), seed=0)
>>> keep = KeepBest(lambda agent: -agent.steps, every=100)      # a toy score: earliest is best
>>> _ = train(env, agent, total_steps=400, seed=0, verbose=0, callbacks=keep)
>>> len(keep.scores), keep.scores[0][0] >= 100, keep.best_steps == keep.scores[0][0]
(3, True, True)
>>> keep.restore(agent)
"""

from __future__ import annotations

import copy

import numpy as np

from tinyrl._checks import ArgumentTypeError, check_int, fail

__all__ = ["KeepBest"]


class KeepBest:
    """A training callback that keeps the weights of the best-scoring checkpoint.

    Parameters
    ----------
    score : callable
        ``score(agent) -> float``, higher is better (e.g. a protocol score on validation
        starts). Called at the first episode end at or after each checkpoint; a NaN
        score is recorded in ``scores`` but never kept as the best.
    every : int >= 1
        Environment steps between checkpoints.
    start : int >= 0
        No checkpoint before this many steps (the first is at ``max(start, every)``).
    networks : tuple of str
        The agent's attributes that act (``("q_network",)`` for DQN; ``("theta", "obs_rms")``
        for PPO: all its weights and log sigma as one vector, and its observation
        statistics). A network is restored with ``load_parameters_from``, an array in place
        (views into it stay valid; a changed shape is a ``ValueError``), anything else (and
        a value that was None at the checkpoint) as a deep copy.

    Attributes
    ----------
    scores : list of (int, float)
        (total environment steps, score) of every checkpoint, in order.
    best_score : float or None
    best_steps : int or None
        Where the best checkpoint was taken.
    """

    def __init__(self, score, every, *, start=0, networks=("q_network",)):
        if not callable(score):
            fail("score", "a callable score(agent) -> float", score, error=ArgumentTypeError)
        self.score = score
        self.every = check_int("every", every, low=1)
        self.start = check_int("start", start, low=0)
        if (
            isinstance(networks, str)
            or not networks
            or not all(isinstance(n, str) for n in networks)
        ):
            fail("networks", "a non-empty tuple of attribute names", networks)
        self.networks = tuple(networks)
        self.scores: list = []
        self.best_score = self.best_steps = None
        self._best: dict | None = None
        self._next = max(self.start, self.every)

    def __call__(self, event) -> bool:
        """Score the agent if a checkpoint is due; never stops training."""
        if event.total_steps < self._next:
            return False
        while self._next <= event.total_steps:  # one score even if an episode spans several
            self._next += self.every
        value = float(self.score(event.agent))
        self.scores.append((event.total_steps, value))
        if value == value and (self.best_score is None or value > self.best_score):  # NaN: never
            self.best_score, self.best_steps = value, event.total_steps
            self._best = {name: _snapshot(getattr(event.agent, name)) for name in self.networks}
        return False

    def restore(self, agent) -> None:
        """Load the best checkpoint's weights into ``agent`` (nothing if none was taken)."""
        if self._best is None:
            return
        for name, saved in self._best.items():
            current = getattr(agent, name)
            if hasattr(current, "load_parameters_from") and hasattr(saved, "load_parameters_from"):
                current.load_parameters_from(saved)
            elif isinstance(current, np.ndarray) and isinstance(saved, np.ndarray):
                if current.shape != saved.shape:  # [...] = would broadcast (1,) into anything
                    fail(name, f"an array of shape {saved.shape}, as checkpointed", current.shape)
                current[...] = saved
            else:
                setattr(agent, name, copy.deepcopy(saved))

    def __repr__(self):
        return (
            f"KeepBest(every={self.every}, start={self.start}, checkpoints={len(self.scores)}, "
            f"best_score={self.best_score}, best_steps={self.best_steps})"
        )


def _snapshot(value):
    """A copy of ``value`` that shares no array with it."""
    return value.copy() if hasattr(value, "load_parameters_from") else copy.deepcopy(value)
