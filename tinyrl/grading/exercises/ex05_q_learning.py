"""Exercise 05, Q-learning: epsilon-greedy, the Q-learning update, the discretiser, a training loop.

The student writes ``epsilon_greedy(q_values, epsilon, rng)``, ``q_learning_update(Q, state,
action, reward, next_state, terminated, alpha, gamma)``, ``discretize(obs, low, high,
buckets)`` and ``q_learning(env, episodes, alpha, gamma, epsilon, seed)``. The references are
:class:`tinyrl.agents.EpsilonGreedy`, :func:`tinyrl.agents.tabular.q_learning_update`,
:class:`tinyrl.agents.QLearning` with :func:`tinyrl.agents.train` (the whole loop) and
:class:`tinyrl.envs.DiscretizeObservation`.

Two checks compare behaviour rather than numbers, because a correct student may draw random
numbers in another order than tinyrl does: epsilon-greedy is graded on the action
frequencies of many seeded calls, and the training loop on what it learns on the cliff
world of Sutton & Barto (example 6.6): Q-learning's greedy path runs along the cliff edge
(return -13) with max_a Q(start, a) = -13, while SARSA's values are those of the cautious
epsilon-greedy policy, lower than -13.
"""
import numpy as np

from tinyrl.agents import EpsilonGreedy, QLearning, train
from tinyrl.agents.tabular import q_learning_update
from tinyrl.envs import CartPole, DiscretizeObservation
from tinyrl.grading.spec import Check, Exercise, Mistake, allclose

FREQUENCY_TOL = 0.05    # 5000 calls per case: two right answers differ by < 0.01 (1 sd),
#                         a known mistake by >= 0.1 (epsilon / n_actions, or (1 - epsilon) / 2)


# -- epsilon-greedy ------------------------------------------------------------------------
def action_frequencies(f, q_values, epsilon, seed):
    """How often each action comes out of 5000 calls sharing one seeded generator."""
    rng = np.random.default_rng(seed)
    counts = np.zeros(len(q_values))
    for _ in range(5000):
        counts[int(f(q_values.copy(), epsilon, rng))] += 1
    return counts / 5000


def epsilon_greedy_inputs(rng):
    q = rng.normal(size=int(rng.integers(3, 5)))                     # (n_actions,)
    q[rng.choice(np.flatnonzero(q < q.max()))] = q.max()             # a tie for the best
    return q, float(rng.uniform(0.4, 0.7)), int(rng.integers(2**31))


def ref_epsilon_greedy(q_values, epsilon, rng):
    return EpsilonGreedy.sample(q_values, rng, epsilon)       # select() without its checks


def _eg_never_explores(q_values, epsilon, rng):
    return ref_epsilon_greedy(q_values, 0.0, rng)


def _eg_first_of_ties(q_values, epsilon, rng):
    return int(rng.integers(len(q_values))) if rng.random() < epsilon else int(np.argmax(q_values))


# -- the Q-learning update -----------------------------------------------------------------
def apply_updates(f, Q, states, actions, rewards, next_states, terminated, alpha, gamma):
    """Feed a sequence of transitions to the update, in order; return the final table."""
    for i in range(len(states)):
        out = f(Q, int(states[i]), int(actions[i]), float(rewards[i]), int(next_states[i]),
                bool(terminated[i]), alpha, gamma)
        Q = Q if out is None else out
    return Q


def update_inputs(rng):
    S, A, n = int(rng.integers(4, 8)), int(rng.integers(2, 5)), 8
    terminated = np.zeros(n, dtype=bool)
    terminated[rng.choice(n, size=3, replace=False)] = True
    return (rng.normal(size=(S, A)), rng.integers(0, S, n), rng.integers(0, A, n),
            rng.normal(size=n), rng.integers(0, S, n), terminated,
            float(rng.uniform(0.1, 0.9)), float(rng.uniform(0.5, 0.99)))


def ref_update(Q, state, action, reward, next_state, terminated, alpha, gamma):
    Q = Q.copy()
    q_learning_update(Q, state, action, reward, next_state, terminated, alpha, gamma)
    return Q


def _target(Q, reward, next_state, terminated, gamma):
    return reward if terminated else reward + gamma * Q[next_state].max()


def _bootstrap_terminated(Q, s, a, r, s_next, terminated, alpha, gamma):
    Q = Q.copy()
    Q[s, a] += alpha * (_target(Q, r, s_next, False, gamma) - Q[s, a])
    return Q


def _td_error_sign(Q, s, a, r, s_next, terminated, alpha, gamma):
    Q = Q.copy()
    Q[s, a] -= alpha * (_target(Q, r, s_next, terminated, gamma) - Q[s, a])
    return Q


def _no_learning_rate(Q, s, a, r, s_next, terminated, alpha, gamma):
    Q = Q.copy()
    Q[s, a] = _target(Q, r, s_next, terminated, gamma)
    return Q


_UPDATE_MISTAKES = (
    Mistake("bootstrap_terminated", "your update bootstraps from a terminated state: when "
            "terminated is True the target is r alone, since s' has no future",
            _bootstrap_terminated),
    Mistake("td_error_sign", "your update moves Q(s, a) away from the target: the TD error "
            "is target - Q(s, a), and Q(s, a) += alpha * TD error", _td_error_sign),
    Mistake("no_learning_rate", "your update replaces Q(s, a) by the target: it should move "
            "it only a step alpha towards it", _no_learning_rate),
)


# -- the discretiser -----------------------------------------------------------------------
def discretize_inputs(rng):
    high = rng.uniform(0.5, 3.0, size=4)
    low = -rng.uniform(0.5, 3.0, size=4)
    obs = rng.uniform(1.3 * low, 1.3 * high, size=(int(rng.integers(10, 20)), 4))  # some outside
    buckets = rng.integers(1, 13, size=4)
    return obs, low, high, buckets


def ref_discretize(obs, low, high, buckets):
    wrapper = DiscretizeObservation(CartPole(), buckets=tuple(int(b) for b in buckets),
                                    low=low, high=high)
    return np.array([wrapper.bucket_of(wrapper.observation(x)) for x in obs])     # (batch, 4)


def _scaled(obs, low, high):
    return (np.clip(obs, low, high) - low) / (high - low)                         # in [0, 1]


_DISCRETIZE_MISTAKES = (
    Mistake("buckets_off_by_one", "your buckets are off by one: with b buckets of equal "
            "width, x falls into floor(b * (x - low) / (high - low)), clipped to b - 1",
            lambda obs, low, high, b: np.minimum((_scaled(obs, low, high) * (b - 1)).astype(int),
                                                 b - 1)),
    Mistake("top_edge", "an observation at (or beyond) high gets bucket b, one past the "
            "last: clip the index to b - 1",
            lambda obs, low, high, b: (_scaled(obs, low, high) * b).astype(int)),
    Mistake("no_clipping", "observations outside [low, high] get buckets outside "
            "0 .. b-1: clip them to the bounds first",
            lambda obs, low, high, b: np.minimum(((obs - low) / (high - low) * b).astype(int),
                                                 b - 1)),
    Mistake("tutorial_rounding", "you used the tutorial's round((b - 1) * scaling); this "
            "exercise uses equal-width buckets, floor(b * scaling) clipped to b - 1 "
            "(tinyrl.envs.DiscretizeObservation, as in Gymnasium)",
            lambda obs, low, high, b: np.rint(_scaled(obs, low, high) * (b - 1)).astype(int)),
)


# -- the training loop on the cliff world --------------------------------------------------
def cliff_run(f, episodes, alpha, epsilon, seed):
    """Train ``f`` on a 4 x 12 cliff world; return (Q, return of the greedy path).

    Episodes are truncated after 100 steps, so a loop whose updates run away still ends.
    """

    class Space:
        """Discrete(n), with what a loop may ask of Gymnasium's space."""

        def __init__(self, n):
            self.n, self.shape, self.start = n, (), 0
            self.rng = np.random.default_rng(seed)

        def seed(self, value=None):
            self.rng = np.random.default_rng(value)

        def sample(self):
            return int(self.rng.integers(self.n))

        def contains(self, x):
            return isinstance(x, (int, np.integer)) and 0 <= x < self.n

    class CliffWalking:
        """Sutton & Barto's example 6.6: start bottom left, goal bottom right, the cells
        between them are the cliff (-100, back to the start); -1 per step."""

        def __init__(self):
            self.observation_space, self.action_space = Space(48), Space(4)
            self.state = 36

        def reset(self, *, seed=None, options=None):
            self.state, self.steps = 36, 0
            return 36, {}

        def step(self, action):
            self.steps += 1
            truncated = self.steps >= 100
            row, col = divmod(self.state, 12)
            d_row, d_col = ((-1, 0), (0, 1), (1, 0), (0, -1))[int(action)]
            row, col = min(max(row + d_row, 0), 3), min(max(col + d_col, 0), 11)
            if row == 3 and 0 < col < 11:
                self.state = 36
                return 36, -100.0, False, truncated, {}
            self.state = row * 12 + col
            return self.state, -1.0, self.state == 47, truncated, {}

    Q = np.asarray(f(CliffWalking(), episodes=episodes, alpha=alpha, gamma=1.0,
                     epsilon=epsilon, seed=seed), dtype=float)
    env, total = CliffWalking(), 0.0
    state, _ = env.reset()
    if Q.shape == (48, 4):
        for _ in range(100):
            state, reward, terminated, _, _ = env.step(int(np.argmax(Q[state])))
            total += reward
            if terminated:
                break
    return Q, total


def loop_inputs(rng):
    return 100, float(rng.uniform(0.4, 0.6)), 0.1, int(rng.integers(2**31))


def ref_q_learning(env, *, episodes, alpha, gamma, epsilon, seed):
    agent = QLearning(env.observation_space, env.action_space, alpha=alpha, gamma=gamma,
                      epsilon=epsilon, initial_q=0.0, seed=seed)
    train(env, agent, episodes=episodes, seed=seed, verbose=0)
    return agent.Q


def _sarsa_loop(env, *, episodes, alpha, gamma, epsilon, seed):
    from tinyrl.agents import Sarsa
    agent = Sarsa(env.observation_space, env.action_space, alpha=alpha, gamma=gamma,
                  epsilon=epsilon, initial_q=0.0, seed=seed)
    train(env, agent, episodes=episodes, seed=seed, verbose=0)
    return agent.Q


def _what_was_learned(Q, greedy_return):
    best_at_start = float(np.max(Q[36]))
    if greedy_return == -13 and abs(best_at_start + 13) < 0.5:
        return "optimal"
    if greedy_return >= -100 and -100 < best_at_start < -13.5:
        return "cautious"
    return "other"


def learned_like(output, expected):
    """Same kind of result: Q-learning's optimal values, SARSA-like cautious ones, or else."""
    Q, greedy_return = output
    if np.shape(Q) != (48, 4):
        return f"Q has shape {np.shape(Q)}; expected (n_states, n_actions) = (48, 4)"
    if not np.all(np.isfinite(Q)):
        return "Q contains NaN or inf"
    got, want = _what_was_learned(Q, greedy_return), _what_was_learned(*expected)
    if got == want:
        return None
    return (f"after training, the greedy path from the start returns {greedy_return:g} and "
            f"max_a Q(start, a) = {np.max(Q[36]):.3g}; Q-learning with these settings finds "
            f"the shortest path along the cliff edge")


EXERCISE = Exercise(
    id="05",
    title="Q-learning: epsilon-greedy, the update, the discretiser, the training loop",
    # a student's code may use tinyrl.envs, but not its discretiser or tinyrl's agents
    references=("tinyrl.agents", "tinyrl.envs.observation_wrappers"),
    allowed=("tinyrl.envs",),  # loads observation_wrappers too: that one is only flagged
    checks=(
        Check("epsilon_greedy", "epsilon_greedy", 2, epsilon_greedy_inputs, ref_epsilon_greedy,
              description="action frequencies: random with prob. epsilon, ties broken at random",
              call=action_frequencies, compare=allclose(rtol=0, atol=FREQUENCY_TOL),
              mistakes=(Mistake("never_explores", "your policy never explores: with "
                                "probability epsilon it must take a uniformly random action",
                                _eg_never_explores),
                        Mistake("ties_to_first", "ties always go to the first best action "
                                "(np.argmax); break them at random", _eg_first_of_ties))),
        Check("q_learning_update", "q_learning_update", 3, update_inputs, ref_update,
              description="Q(s,a) += alpha [r + gamma max Q(s',.) - Q(s,a)]; r alone if terminated",
              call=apply_updates, mistakes=_UPDATE_MISTAKES, mutable=("Q",)),  # in place, or returned
        Check("discretize", "discretize", 2, discretize_inputs, ref_discretize,
              description="equal-width buckets, clipped to the bounds",
              compare=allclose(rtol=0, atol=0), mistakes=_DISCRETIZE_MISTAKES),
        Check("q_learning", "q_learning", 3, loop_inputs, ref_q_learning,
              description="the training loop learns the optimal cliff path", cases=2,
              call=cliff_run, compare=learned_like,
              mistakes=(Mistake("sarsa_target", "your loop bootstraps from Q(s', a') of the "
                                "action it takes next (SARSA's on-policy target, which learns "
                                "the cautious values of the epsilon-greedy policy); Q-learning "
                                "bootstraps from max_a' Q(s', a')", _sarsa_loop),)),
    ),
)
