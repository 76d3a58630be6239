"""Many independent tabular learners at once: N runs of Q-learning, SARSA or Expected SARSA.

One learning curve says little about an algorithm: Sutton & Barto average their cliff
figures over 100 runs and more. Run one after the other, a sweep over seeds (and learning
rates, and algorithms) costs minutes; here the N runs share one set of NumPy operations on
a table of shape (N, S, A), each row its own independent learner, and their environments
are stepped together (:class:`tinyrl.envs.VectorCartPole`, or :class:`GridCopies` for a
GridWorld). The update of row n is the plain one of :mod:`tinyrl.agents.tabular`,

    delta_n    = r_n + gamma * value_n(s'_n) - Q_n(s_n, a_n)      (value_n = 0 if terminated)
    Q_n(s, a) <- Q_n(s, a) + alpha_n * delta_n

with value the max (Q-learning), Q_n(s', a'_n) (SARSA) or the epsilon-greedy mean
(Expected SARSA); ``tests/agents/test_tabular_runs.py`` holds the two to the same numbers.
Exploration is epsilon-greedy; alpha and epsilon are schedules of each run's finished
episodes (``decay_per="episode"`` of the tabular agents).

>>> from tinyrl.envs import make
>>> env = make("GridWorld-v0", layout="cliff")
>>> runs = TabularRuns(8, 48, 4, method="sarsa", alpha=0.5, epsilon=0.1, gamma=1.0, seed=0)
>>> returns = run_episodes(runs, GridCopies(env, 8), episodes=50, seed=0)
>>> returns.shape                               # (runs, episodes): the return of each episode
(8, 50)
"""

from __future__ import annotations

import numpy as np

from tinyrl._checks import (
    check_choice,
    check_finite_array,
    check_gamma,
    check_int,
    check_number,
    fail,
)
from tinyrl.agents.exploration import EpsilonGreedy
from tinyrl.agents.schedules import as_schedule

__all__ = ["METHODS", "td_update_runs", "epsilon_greedy_runs", "TabularRuns", "GridCopies"]
__all__ += ["run_episodes"]

METHODS = ("q_learning", "sarsa", "expected_sarsa")


def td_update_runs(Q, s, a, r, s_next, terminated, alpha, gamma, method, a_next=None, epsilon=None):
    """One TD update in each of the N tables ``Q`` (N, S, A), in place; returns delta (N,).

    ``s, a, r, s_next, terminated`` and ``alpha`` are arrays of shape (N,) (alpha may be a
    number; alpha_n = 0 leaves table n unchanged). ``method="sarsa"`` needs ``a_next`` (N,),
    ``"expected_sarsa"`` the epsilon (N,) of its epsilon-greedy policy.
    """
    rows = np.arange(len(Q))
    q_next = Q[rows, s_next]  # (N, A)
    if method == "q_learning":
        value = q_next.max(axis=1)
    elif method == "sarsa":
        value = q_next[rows, a_next]
    else:  # pi(. | s') of epsilon-greedy, exactly as EpsilonGreedy.probabilities computes it
        pi = EpsilonGreedy._probabilities(q_next, np.asarray(epsilon, dtype=float)[:, None])
        value = np.einsum("na,na->n", pi, q_next)
    target = np.where(terminated, r, r + gamma * value)
    delta = target - Q[rows, s, a]
    Q[rows, s, a] += alpha * delta
    return delta


def epsilon_greedy_runs(q, epsilon, rng):
    """One action per row of ``q`` (N, A): uniform with probability epsilon (N,) or a number,
    else the row's argmax, a tie broken uniformly at random."""
    n, k = q.shape
    best = q == q.max(axis=1, keepdims=True)  # (N, A)
    greedy = np.argmax(np.where(best, rng.random((n, k)), -1.0), axis=1)
    uniform = rng.integers(k, size=n)
    return np.where(rng.random(n) < epsilon, uniform, greedy)


def _per_run(rate, name, n_runs):
    """A function episodes (N,) -> rates (N,) from a number, a Schedule or an ndarray."""
    if not isinstance(rate, np.ndarray):
        return as_schedule(rate, name, low=0, high=1)
    table = check_finite_array(name, rate)
    if table.ndim not in (1, 2) or len(table) != n_runs:
        fail(name, f"an ndarray of shape ({n_runs},) or ({n_runs}, T)", rate)
    if np.any((table < 0) | (table > 1)):
        fail(name, "rates in [0, 1]", rate)
    if table.ndim == 1:
        return lambda episodes: table
    rows, last = np.arange(n_runs), table.shape[1] - 1
    return lambda episodes: table[rows, np.minimum(episodes, last)]


class TabularRuns:
    """N independent tabular learners, one table each: ``Q`` of shape (N, S, A).

    Parameters
    ----------
    n_runs, n_states, n_actions : int
    method : {"q_learning", "sarsa", "expected_sarsa"}
    alpha, epsilon : float or Schedule
        Functions of each run's finished episodes. Either may also be an ndarray: of shape
        (N,), a constant rate per run (a sweep over alpha in one batch), or (N, T), run n's
        rate in its episode t (the last column from episode T on).
    gamma : float in [0, 1]
    initial_q : float
    seed : int or None
        One ``numpy.random.Generator`` for all runs (exploration and ties).
    """

    def __init__(
        self,
        n_runs,
        n_states,
        n_actions,
        *,
        method="q_learning",
        alpha=0.1,
        epsilon=0.1,
        gamma=0.99,
        initial_q=0.0,
        seed=None,
    ):
        self.n_runs = check_int("n_runs", n_runs, low=1)
        shape = (self.n_runs, check_int("n_states", n_states, low=1))
        shape += (check_int("n_actions", n_actions, low=1),)
        self.method = check_choice("method", method, METHODS)
        self.alpha = _per_run(alpha, "alpha", self.n_runs)
        self.epsilon = _per_run(epsilon, "epsilon", self.n_runs)
        self.gamma = check_gamma(gamma)
        self.Q = np.full(shape, check_number("initial_q", initial_q))
        self.episodes = np.zeros(self.n_runs, dtype=np.int64)  # finished, per run
        self.rng = np.random.default_rng(check_int("seed", seed, low=0, allow_none=True))

    def act(self, s, explore=True):
        """Actions (N,) in states ``s`` (N,): epsilon-greedy, or greedy if not explore."""
        eps = self.epsilon(self.episodes) if explore else 0.0
        return epsilon_greedy_runs(self.Q[np.arange(self.n_runs), s], eps, self.rng)

    def observe(self, s, a, r, s_next, terminated, truncated, active):
        """One TD update in the rows where ``active`` (N,) is True; returns the next actions.

        SARSA draws a' (the action it then takes) before its update, as Sutton and Barto's
        algorithm does; Q-learning and Expected SARSA choose it after theirs.
        """
        alpha = np.where(active, self.alpha(self.episodes), 0.0)
        eps = self.epsilon(self.episodes)
        a_next = self.act(s_next) if self.method == "sarsa" else None
        td_update_runs(
            self.Q, s, a, r, s_next, terminated, alpha, self.gamma, self.method, a_next, eps
        )
        self.episodes += active & (terminated | truncated)
        return a_next if a_next is not None else self.act(s_next)


class GridCopies:
    """N copies of a GridWorld stepped together, with the API of a vector env.

    Built from the world's exact model (``mdp(sparse=True)``: successors, probabilities and
    rewards of shape (S, A, K)), so the slips and the cliff are the env's own. Autoreset as
    :class:`tinyrl.envs.VectorCartPole` (mode NEXT_STEP): the step after a copy's episode
    ended resets it, ignores its action and returns reward 0.
    """

    def __init__(self, env, num_envs, *, max_episode_steps=None):
        world = env.unwrapped
        model = world.mdp(sparse=True)
        self.num_envs = check_int("num_envs", num_envs, low=1)
        self.successors, self.rewards = model.successors, model.rewards  # (S, A, K)
        self.cumulative = np.cumsum(model.probabilities, axis=-1)  # (S, A, K)
        self.terminal = np.asarray(model.terminal, dtype=bool)  # (S,)
        self.start = int(world.start_state)
        self.max_episode_steps = check_int(
            "max_episode_steps", max_episode_steps, low=1, allow_none=True
        )

    def reset(self, *, seed=None):
        self.rng = np.random.default_rng(seed)
        self.state = np.full(self.num_envs, self.start, dtype=np.int64)
        self.steps = np.zeros(self.num_envs, dtype=np.int64)
        self.prev_done = np.zeros(self.num_envs, dtype=bool)
        return self.state.copy(), {}

    def step(self, actions):
        s, u = self.state, self.rng.random(self.num_envs)
        k = (u[:, None] >= self.cumulative[s, actions]).sum(axis=1)  # the outcome drawn
        k = np.minimum(k, self.cumulative.shape[-1] - 1)
        reward = self.rewards[s, actions, k].astype(float)
        self.state = self.successors[s, actions, k]
        self.steps += 1
        terminated = self.terminal[self.state]
        limit = self.max_episode_steps
        truncated = ~terminated & (self.steps >= limit) if limit else np.zeros_like(terminated)
        done = self.prev_done  # NEXT_STEP autoreset of the copies done last step
        self.state[done], self.steps[done], reward[done] = self.start, 0, 0.0
        terminated, truncated = terminated & ~done, truncated & ~done
        self.prev_done = terminated | truncated
        return self.state.copy(), reward, terminated, truncated, {}


def run_episodes(runs, envs, episodes, *, seed=None, explore=True, state_of=None):
    """Let the N learners of ``runs`` act in ``envs`` until each has ``episodes`` episodes.

    Parameters
    ----------
    runs : TabularRuns
    envs : vector env of ``runs.n_runs`` copies, autoreset mode NEXT_STEP
        (:class:`GridCopies`, :class:`tinyrl.envs.VectorCartPole`).
    episodes : int
    seed : int, optional
        Passed to ``envs.reset``.
    explore : bool
        True: learn (epsilon-greedy, TD updates); False: evaluate the greedy policies.
    state_of : callable, optional
        Observations (N, ...) -> state indices (N,), e.g. ``DiscretizeObservation.indices``.

    Returns
    -------
    ndarray of shape (N, episodes)
        The (undiscounted) return of every episode of every run.
    """
    episodes = check_int("episodes", episodes, low=1)
    state_of = state_of or (lambda obs: obs)
    obs, _ = envs.reset(seed=seed)
    s = state_of(obs)
    a = runs.act(s, explore)
    returns = np.zeros((runs.n_runs, episodes))
    total = np.zeros(runs.n_runs)
    done = np.zeros(runs.n_runs, dtype=np.int64)  # episodes finished per run
    fresh = np.zeros(runs.n_runs, dtype=bool)  # this step resets the copy: no transition
    while (done < episodes).any():
        obs, r, terminated, truncated, _ = envs.step(a)
        s_next = state_of(obs)
        active = ~fresh & (done < episodes)
        total += np.where(active, r, 0.0)
        if explore:
            a = runs.observe(s, a, r, s_next, terminated, truncated, active)
        else:
            a = runs.act(s_next, explore=False)
        ended = np.flatnonzero(active & (terminated | truncated))
        returns[ended, done[ended]] = total[ended]
        done[ended] += 1
        total[ended] = 0.0
        fresh = terminated | truncated
        s = s_next
    return returns
