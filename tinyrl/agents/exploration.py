"""Exploration: how an agent turns its action values Q(s, .) into the action it takes.

- :class:`EpsilonGreedy` (MIT 6.S094): "with a probability of 1 - epsilon, you perform an
  optimal greedy action. With a probability of epsilon, you perform a random action."
- :class:`Boltzmann` ("Reinforcement learning from zero to deep"): a softmax over the
  action values with temperature k,  P(a | s) = exp(Q(s, a) / k) / sum_j exp(Q(s, a_j) / k);
  random when k is large, greedy as k goes to 0.

Both take their rate (epsilon, or the temperature k) as a number or a
:class:`~tinyrl.agents.schedules.Schedule` of the time ``t`` the agent passes in, and draw
every random number from the ``rng`` they are given, so an agent's seed fixes its actions.
Ties among the best actions are broken at random, not towards the first action: with a
Q-table full of zeros ``argmax`` would otherwise always pick action 0.

>>> rng = np.random.default_rng(0)
>>> EpsilonGreedy(epsilon=0.0).select(np.array([0.0, 2.0, 1.0]), rng)
1
>>> EpsilonGreedy(epsilon=0.5).probabilities(np.array([0.0, 2.0, 1.0]))
array([0.16666667, 0.66666667, 0.16666667])
"""

from __future__ import annotations

import numpy as np

from tinyrl.agents.schedules import as_schedule

__all__ = ["EpsilonGreedy", "Boltzmann", "greedy_action"]


def _check_q(q_values) -> np.ndarray:
    q = np.asarray(q_values, dtype=np.float64)
    if q.ndim not in (1, 2) or q.shape[-1] == 0:
        raise ValueError(
            f"q_values: expected an array of shape (n_actions,) or (batch, "
            f"n_actions), got shape {q.shape}"
        )
    return q


def greedy_action(q_values: np.ndarray, rng: np.random.Generator) -> int:
    """argmax_a Q(s, a), a tie among the best actions broken uniformly at random.

    Parameters
    ----------
    q_values : ndarray of shape (n_actions,)
    rng : numpy.random.Generator
        Used only when there is a tie.
    """
    a = q_values.argmax()
    is_best = q_values == q_values[a]  # (n_actions,)
    if np.count_nonzero(is_best) == 1:  # the usual case once Q is learned: no tie, no draw
        return int(a)
    best = is_best.nonzero()[0]  # (n_best,)
    return int(best[rng.integers(best.size)])


def _greedy_mask(q: np.ndarray) -> np.ndarray:
    """Uniform probabilities over the best actions of each row, zero elsewhere."""
    best = q == q.max(axis=-1, keepdims=True)  # (..., n_actions)
    return best / best.sum(axis=-1, keepdims=True)


class _Exploration:
    """What both strategies share: a rate schedule, checked ``select`` and ``probabilities``.

    A subclass sets ``self.schedule`` and implements ``sample(q, rng, rate)`` (one action,
    no checks: the hot loop of an agent that already knows the rate) and
    ``_probabilities(q, rate)`` (pi(. | s) for every row of q).
    """

    def rate(self, t: int = 0) -> float:
        """The exploration rate (epsilon, or the temperature k) at time t."""
        return self.schedule(t)

    def select(self, q_values, rng: np.random.Generator, t: int = 0) -> int:
        """One action for one state.

        Parameters
        ----------
        q_values : ndarray of shape (n_actions,)
        rng : numpy.random.Generator
        t : int
            The time at which the rate's schedule is evaluated.
        """
        q = _check_q(q_values)
        if q.ndim != 1:
            raise ValueError(
                f"select takes the q_values of one state, shape (n_actions,), got shape {q.shape}"
            )
        return self.sample(q, rng, self.rate(t))

    def probabilities(self, q_values, t: int = 0) -> np.ndarray:
        """pi(a | s) for every action, vectorised over a batch of states.

        Parameters
        ----------
        q_values : ndarray of shape (n_actions,) or (batch, n_actions)
        t : int

        Returns
        -------
        ndarray of the same shape, each row summing to 1.
        """
        return self._probabilities(_check_q(q_values), self.rate(t))


class EpsilonGreedy(_Exploration):
    """A random action with probability epsilon, otherwise the greedy action.

    pi(a | s) = epsilon / n_actions + (1 - epsilon) * [a is a best action] / n_best

    Parameters
    ----------
    epsilon : float in [0, 1] or Schedule
        The exploration rate; a schedule is evaluated at the ``t`` given to :meth:`select`.
    """

    def __init__(self, epsilon=0.1):
        self.epsilon = self.schedule = as_schedule(epsilon, "epsilon", low=0, high=1)

    def __repr__(self):
        return f"EpsilonGreedy(epsilon={self.epsilon!r})"

    @staticmethod
    def random_action(rng: np.random.Generator, rate: float, n_actions: int) -> int | None:
        """With probability epsilon = ``rate`` a uniformly random action index, else None.

        The exploring half of the rule, for an agent whose greedy action costs a forward
        pass (DQN): it computes that action only when this returns None. Draws
        ``rng.random()``, then ``rng.integers(n_actions)`` when exploring.
        """
        if rng.random() < rate:
            return int(rng.integers(n_actions))
        return None

    @staticmethod
    def sample(q: np.ndarray, rng: np.random.Generator, rate: float) -> int:
        """One action with epsilon = ``rate``; no input checks (an agent's hot loop)."""
        a = EpsilonGreedy.random_action(rng, rate, q.shape[-1])
        return greedy_action(q, rng) if a is None else a

    @staticmethod
    def _probabilities(q, rate):
        return rate / q.shape[-1] + (1.0 - rate) * _greedy_mask(q)


class Boltzmann(_Exploration):
    """Softmax exploration: P(a | s) = exp(Q(s, a) / k) / sum_j exp(Q(s, a_j) / k).

    Parameters
    ----------
    temperature : float > 0 or Schedule
        k; large k explores (nearly uniform), small k exploits. The softmax subtracts the
        row maximum before exponentiating, so it does not overflow for large Q / k.
    """

    def __init__(self, temperature=1.0):
        self.temperature = self.schedule = as_schedule(
            temperature, "temperature", low=0, low_open=True
        )

    def __repr__(self):
        return f"Boltzmann(temperature={self.temperature!r})"

    @staticmethod
    def _probabilities(q, rate):
        z = q / rate
        z = np.exp(z - z.max(axis=-1, keepdims=True))  # stable: the largest term is exp(0)
        return z / z.sum(axis=-1, keepdims=True)

    @classmethod
    def sample(cls, q: np.ndarray, rng: np.random.Generator, rate: float) -> int:
        """One action with temperature k = ``rate``, by inverse-CDF sampling; no input checks."""
        cdf = np.cumsum(cls._probabilities(q, rate))  # (n_actions,)
        return min(int(np.searchsorted(cdf, rng.random() * cdf[-1], side="right")), q.size - 1)
