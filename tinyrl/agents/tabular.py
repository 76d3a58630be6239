"""Tabular TD control: Q-learning, SARSA and Expected SARSA on a table Q (n_states, n_actions).

All three move Q(s, a) towards a TD target by a step of size alpha (the lecture's update,
"take the old estimate and add, based on the learning rate alpha from 0 to 1, ..."):

    delta    = target - Q(s, a)                     (the TD error)
    Q(s, a) <- Q(s, a) + alpha * delta              (= (1 - alpha) Q(s, a) + alpha * target)

and differ only in the value of s' inside the target r + gamma * value(s'); the three
functions below are the three updates, and the agent classes call them:

    q_learning_update       value(s') = max_a' Q(s', a')              (off-policy: greedy)
    sarsa_update            value(s') = Q(s', a'), a' the next action (on-policy)
    expected_sarsa_update   value(s') = sum_a' pi(a' | s') Q(s', a')  (on-policy, no noise)

If ``terminated``, s' is a terminal state of the MDP and has no future: target = r. If only
``truncated`` (a time limit ran out), s' is an ordinary state and the target bootstraps from it.

Observations and actions must come from Discrete spaces (anything with ``n`` and shape ``()``,
tinyrl's or gymnasium's). For a continuous (Box) observation such as CartPole's, wrap the env
in ``tinyrl.envs.DiscretizeObservation`` first.

>>> from types import SimpleNamespace as Space
>>> agent = QLearning(Space(n=2, shape=()), Space(n=2, shape=()), alpha=0.5, gamma=0.9, seed=0)
>>> agent.observe(0, 1, 1.0, 1, terminated=True, truncated=False)   # target = r = 1
{'td_error': 1.0}
>>> float(agent.Q[0, 1])                                             # 0 + 0.5 * (1 - 0)
0.5
"""

from __future__ import annotations

import numpy as np

from tinyrl._checks import (
    ArgumentTypeError,
    check_bool,
    check_choice,
    check_gamma,
    check_index,
    check_int,
    check_number,
    check_reward,
    fail,
)
from tinyrl.agents._lookup import ScheduleLookup
from tinyrl.agents.exploration import Boltzmann, EpsilonGreedy, greedy_action
from tinyrl.agents.schedules import as_schedule

__all__ = [
    "TabularAgent",
    "QLearning",
    "Sarsa",
    "ExpectedSarsa",
    "q_learning_update",
    "sarsa_update",
    "expected_sarsa_update",
]


def q_learning_update(Q, s, a, r, s_next, terminated, alpha, gamma) -> float:
    """Q(s, a) <- Q(s, a) + alpha * (r + gamma * max_a' Q(s', a') - Q(s, a)), in place.

    The target is r alone if ``terminated``. ``Q`` is an ndarray of shape (n_states,
    n_actions), ``s``, ``a``, ``s_next`` are indices into it. Returns the TD error delta.
    """
    target = r if terminated else r + gamma * Q[s_next].max()
    delta = target - Q[s, a]
    Q[s, a] += alpha * delta
    return delta


def sarsa_update(Q, s, a, r, s_next, a_next, terminated, alpha, gamma) -> float:
    """Q(s, a) <- Q(s, a) + alpha * (r + gamma * Q(s', a') - Q(s, a)), in place.

    ``a_next`` is the action the agent takes in s' (unused if ``terminated``: target = r).
    Returns the TD error delta.
    """
    target = r if terminated else r + gamma * Q[s_next, a_next]
    delta = target - Q[s, a]
    Q[s, a] += alpha * delta
    return delta


def expected_sarsa_update(Q, s, a, r, s_next, pi_next, terminated, alpha, gamma) -> float:
    """Q(s, a) <- Q(s, a) + alpha * (r + gamma * sum_a' pi(a' | s') Q(s', a') - Q(s, a)).

    In place; ``pi_next`` is pi(. | s'), an ndarray of shape (n_actions,) (unused if
    ``terminated``: target = r). Returns the TD error delta.
    """
    target = r if terminated else r + gamma * float(pi_next @ Q[s_next])
    delta = target - Q[s, a]
    Q[s, a] += alpha * delta
    return delta


def _discrete_size(space, name: str) -> tuple[int, int]:
    """(n, start) of a Discrete space, duck-typed; a clear error for anything else."""
    n = getattr(space, "n", None)
    if n is not None and tuple(getattr(space, "shape", ()) or ()) == ():
        return (
            check_int(f"{name}.n", n, low=1),
            check_int(f"{name}.start", getattr(space, "start", 0)),
        )
    if name == "observation_space" and hasattr(space, "low") and hasattr(space, "high"):
        raise TypeError(
            f"a tabular agent needs a Discrete observation_space, got the continuous "
            f"{space!r}; wrap the env in tinyrl.envs.DiscretizeObservation (e.g. "
            f"DiscretizeObservation(env, buckets=(1, 1, 6, 12), low=..., high=...) "
            f"for CartPole), which observes one bucket index, and pass its spaces"
        )
    raise TypeError(f"a tabular agent needs a Discrete {name} (with n and shape ()), got {space!r}")


class TabularAgent:
    """What Q-learning, SARSA and Expected SARSA share: the table, acting, the update.

    Parameters
    ----------
    observation_space, action_space : Discrete spaces
        Give n_states and n_actions.
    alpha : float in [0, 1] or Schedule
        The learning rate.
    gamma : float in [0, 1]
        The discount factor.
    epsilon : float in [0, 1] or Schedule, default 0.1
        Exploration rate of epsilon-greedy; not allowed together with ``exploration``.
    exploration : EpsilonGreedy or Boltzmann, optional
        The exploration strategy, if not epsilon-greedy with ``epsilon``.
    decay_per : {"episode", "step", "visit"}
        What the time t of the alpha and epsilon schedules counts: finished episodes (as the
        CartPole tutorial does), transitions, or visits: t = earlier updates of this (s, a)
        for alpha and earlier visits of s for epsilon, so that each pair gets its own
        decaying step size (e.g. ``alpha=Polynomial(power=0.8)``).
    initial_q : float
        The initial value of every Q(s, a) (optimistic values encourage exploration).
    seed : int >= 0, None or numpy.random.Generator
        Seeds the agent's own ``numpy.random.Generator`` (exploration and tie breaking), or
        is that generator.

    Attributes
    ----------
    Q : ndarray of shape (n_states, n_actions)
    visits : int ndarray of shape (n_states, n_actions)
        How often each Q(s, a) was updated.
    steps, episodes : int
        Transitions observed and episodes finished so far.
    """

    def __init__(
        self,
        observation_space,
        action_space,
        *,
        alpha=0.1,
        gamma=0.99,
        epsilon=None,
        exploration=None,
        decay_per="episode",
        initial_q=0.0,
        seed=None,
    ):
        self.n_states, self._s0 = _discrete_size(observation_space, "observation_space")
        self.n_actions, self._a0 = _discrete_size(action_space, "action_space")
        self.alpha = as_schedule(alpha, "alpha", low=0, high=1)
        self.gamma = check_gamma(gamma)
        if exploration is None:
            exploration = EpsilonGreedy(0.1 if epsilon is None else epsilon)
        elif epsilon is not None:
            raise ValueError(
                f"give epsilon or exploration, not both; got epsilon={epsilon!r} "
                f"and exploration={exploration!r}"
            )
        if not isinstance(exploration, (EpsilonGreedy, Boltzmann)):
            fail("exploration", "EpsilonGreedy or Boltzmann", exploration, error=ArgumentTypeError)
        self.exploration = exploration
        self.decay_per = check_choice("decay_per", decay_per, ("episode", "step", "visit"))
        self.Q = np.full((self.n_states, self.n_actions), check_number("initial_q", initial_q))
        self.visits = np.zeros((self.n_states, self.n_actions), dtype=np.int64)
        self._alpha_at = ScheduleLookup(self.alpha)  # alpha(t), read from a table
        self._rate_at = ScheduleLookup(self.exploration.schedule)
        if not isinstance(seed, np.random.Generator):
            seed = check_int("seed", seed, low=0, allow_none=True)
        self.rng = np.random.default_rng(seed)
        self.steps = 0
        self.episodes = 0
        self._update_rates()

    @property
    def epsilon(self) -> float:
        """The current exploration rate (the temperature k for Boltzmann exploration)."""
        return self._rate

    def _time(self, s: int) -> int:
        """The t at which the schedules are evaluated for state s (see ``decay_per``)."""
        if self.decay_per == "episode":
            return self.episodes
        if self.decay_per == "step":
            return self.steps
        return int(self.visits[s].sum())

    def _update_rates(self):
        """Look alpha and epsilon up for the next step (per visit: at each use instead)."""
        t = self._time(0)
        self._alpha, self._rate = self._alpha_at(t), self._rate_at(t)

    def _state(self, obs, name: str = "obs") -> int:
        return check_index(name, obs, self.n_states, start=self._s0)

    def _explore(self, s: int) -> int:
        """An action index drawn by the exploration strategy in state s."""
        if self.decay_per == "visit":
            self._rate = self._rate_at(self._time(s))
        return self.exploration.sample(self.Q[s], self.rng, self._rate)

    def act(self, obs, explore: bool = True) -> int:
        """An action for ``obs``: exploring, or greedy (ties broken at random) if not explore."""
        s = self._state(obs)
        a = self._explore(s) if explore else greedy_action(self.Q[s], self.rng)
        return a + self._a0

    def _update(self, s: int, a: int, r, s_next: int, terminated: bool, truncated: bool) -> float:
        """Apply this algorithm's update function (module docstring); return delta."""
        raise NotImplementedError

    def observe(self, obs, action, reward, next_obs, terminated, truncated) -> dict:
        """One TD update from the transition (s, a, r, s'); returns ``{"td_error": |delta|}``.

        States and actions must be ints (or integral NumPy scalars) in their spaces: a float
        is not truncated, and a negative index does not wrap around to the end of Q. The
        reward must be a finite number (one NaN would spread through Q), ``terminated`` and
        ``truncated`` bools (``numpy.bool_`` too; ``"False"`` is not false).
        """
        s, s_next = self._state(obs), self._state(next_obs, "next_obs")
        a = check_index("action", action, self.n_actions, start=self._a0)
        reward = check_reward(reward)
        terminated, truncated = (
            check_bool("terminated", terminated),
            check_bool("truncated", truncated),
        )
        if self.decay_per == "visit":
            self._alpha = self._alpha_at(int(self.visits[s, a]))
        delta = self._update(s, a, reward, s_next, terminated, truncated)
        self.visits[s, a] += 1
        self.steps += 1
        if terminated or truncated:
            self.episodes += 1
            self._end_episode()
        if self.decay_per == "step" or (self.decay_per == "episode" and (terminated or truncated)):
            self._update_rates()
        return {"td_error": abs(float(delta))}

    def _end_episode(self):
        """Hook for subclasses that keep per-episode state."""

    def greedy_policy(self) -> np.ndarray:
        """argmax_a Q(s, a) for every state, ndarray of shape (n_states,) (first best on ties)."""
        return self.Q.argmax(axis=1) + self._a0

    def values(self) -> np.ndarray:
        """max_a Q(s, a) for every state, ndarray of shape (n_states,)."""
        return self.Q.max(axis=1)

    def __repr__(self):
        return (
            f"{type(self).__name__}(n_states={self.n_states}, n_actions={self.n_actions}, "
            f"alpha={self.alpha!r}, gamma={self.gamma}, exploration={self.exploration!r}, "
            f"decay_per={self.decay_per!r})"
        )


class QLearning(TabularAgent):
    """Q-learning: :func:`q_learning_update` at every step. See :class:`TabularAgent`."""

    def _update(self, s, a, r, s_next, terminated, truncated):
        return q_learning_update(self.Q, s, a, r, s_next, terminated, self._alpha, self.gamma)


class Sarsa(TabularAgent):
    """SARSA: :func:`sarsa_update`, with a' the action actually taken next.

    ``observe`` draws a' with the exploration strategy (before updating Q(s, a), as in Sutton
    and Barto's algorithm) and the next ``act(next_obs, explore=True)`` returns that same a',
    so the update and the behaviour agree. See :class:`TabularAgent`.
    """

    def __init__(self, observation_space, action_space, **kwargs):
        super().__init__(observation_space, action_space, **kwargs)
        self._pending = None  # (s', a') chosen in observe, to be returned by the next act

    def _update(self, s, a, r, s_next, terminated, truncated):
        a_next = None
        if not terminated:  # a' is drawn only where the target needs it
            a_next = self._explore(s_next)
            if not truncated:
                self._pending = (s_next, a_next)
        return sarsa_update(self.Q, s, a, r, s_next, a_next, terminated, self._alpha, self.gamma)

    def act(self, obs, explore=True):
        if explore and self._pending is not None:
            (s_pending, a_pending), self._pending = self._pending, None
            if self._state(obs) == s_pending:
                return a_pending + self._a0
        return super().act(obs, explore)

    def _end_episode(self):
        self._pending = None


class ExpectedSarsa(TabularAgent):
    """Expected SARSA: :func:`expected_sarsa_update`, pi the exploration strategy's policy.

    See :class:`TabularAgent`.
    """

    def _update(self, s, a, r, s_next, terminated, truncated):
        pi = (
            None
            if terminated
            else self.exploration.probabilities(self.Q[s_next], self._time(s_next))
        )  # (n_actions,)
        return expected_sarsa_update(
            self.Q, s, a, r, s_next, pi, terminated, self._alpha, self.gamma
        )
