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
world of Sutton & Barto (example 6.6; ``GridWorld(layout="cliff")``, the notebook's env:
38 states, the 48 cells of the 4 x 12 grid less the 10 of the cliff, which the agent never
occupies; Gymnasium's CliffWalking numbers all 48 cells): Q-learning's greedy path runs
along the cliff edge (return -13) with max_a Q(start, a) = -(1 + gamma + ... + gamma^12),
while SARSA's values are those of the cautious epsilon-greedy policy, lower than that, and
a loop without the discount learns -13. Every case has gamma < 1.
"""

import numpy as np

from tinyrl.agents import EpsilonGreedy, QLearning, train
from tinyrl.agents.tabular import q_learning_update
from tinyrl.envs import CartPole, DiscretizeObservation
from tinyrl.grading.spec import Check, Exercise, Mistake, allclose

FREQUENCY_TOL = 0.05  # 5000 calls per case: two right answers differ by < 0.01 (1 sd),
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
    q = rng.normal(size=int(rng.integers(3, 5)))  # (n_actions,)
    q[rng.choice(np.flatnonzero(q < q.max()))] = q.max()  # a tie for the best
    return q, float(rng.uniform(0.4, 0.7)), int(rng.integers(2**31))


def ref_epsilon_greedy(q_values, epsilon, rng):
    return EpsilonGreedy.sample(q_values, rng, epsilon)  # select() without its checks


def _eg_never_explores(q_values, epsilon, rng):
    return ref_epsilon_greedy(q_values, 0.0, rng)


def _eg_first_of_ties(q_values, epsilon, rng):
    return int(rng.integers(len(q_values))) if rng.random() < epsilon else int(np.argmax(q_values))


def _eg_explores_non_greedy(q_values, epsilon, rng):
    """Explores only among the actions that are not best."""
    best = np.flatnonzero(q_values == q_values.max())
    others = np.flatnonzero(q_values < q_values.max())
    return int(rng.choice(others if rng.random() < epsilon and len(others) else best))


# -- the Q-learning update -----------------------------------------------------------------
def apply_updates(f, Q, states, actions, rewards, next_states, terminated, alpha, gamma):
    """Feed a sequence of transitions to the update, in order; return the final table."""
    for i in range(len(states)):
        out = f(
            Q,
            int(states[i]),
            int(actions[i]),
            float(rewards[i]),
            int(next_states[i]),
            bool(terminated[i]),
            alpha,
            gamma,
        )
        Q = Q if out is None else out
    return Q


def update_inputs(rng):
    S, A, n = int(rng.integers(4, 8)), int(rng.integers(2, 5)), 8
    terminated = np.zeros(n, dtype=bool)
    terminated[rng.choice(n, size=3, replace=False)] = True
    return (
        rng.normal(size=(S, A)),
        rng.integers(0, S, n),
        rng.integers(0, A, n),
        rng.normal(size=n),
        rng.integers(0, S, n),
        terminated,
        float(rng.uniform(0.1, 0.9)),
        float(rng.uniform(0.5, 0.99)),
    )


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


def _no_discount(Q, s, a, r, s_next, terminated, alpha, gamma):
    return ref_update(Q, s, a, r, s_next, terminated, alpha, 1.0)


def _next_same_action(Q, s, a, r, s_next, terminated, alpha, gamma):
    Q = Q.copy()
    target = r if terminated else r + gamma * Q[s_next, a]
    Q[s, a] += alpha * (target - Q[s, a])
    return Q


_UPDATE_MISTAKES = (
    Mistake(
        "bootstrap_terminated",
        "your update bootstraps from a terminated state: when "
        "terminated is True the target is r alone, since s' has no future",
        _bootstrap_terminated,
    ),
    Mistake(
        "td_error_sign",
        "your update moves Q(s, a) away from the target: the TD error "
        "is target - Q(s, a), and Q(s, a) += alpha * TD error",
        _td_error_sign,
    ),
    Mistake(
        "no_learning_rate",
        "your update replaces Q(s, a) by the target: it should move "
        "it only a step alpha towards it",
        _no_learning_rate,
    ),
    Mistake(
        "no_discount",
        "your update ignores the discount: the target is r + gamma max_a' Q(s', a')",
        _no_discount,
    ),
    Mistake(
        "next_same_action",
        "your target uses Q(s', a) of the action just taken; "
        "Q-learning bootstraps from the best action in s': r + gamma max_a' Q(s', a')",
        _next_same_action,
    ),
)


# -- the discretiser -----------------------------------------------------------------------
def discretize_inputs(rng):
    high = rng.uniform(0.5, 3.0, size=4)
    low = -rng.uniform(0.5, 3.0, size=4)
    obs = rng.uniform(1.3 * low, 1.3 * high, size=(int(rng.integers(10, 20)), 4))  # some outside
    buckets = rng.integers(1, 13, size=4)
    return obs, low, high, buckets


def ref_discretize(obs, low, high, buckets):
    wrapper = DiscretizeObservation(
        CartPole(), buckets=tuple(int(b) for b in buckets), low=low, high=high
    )
    return np.array([wrapper.bucket_of(wrapper.observation(x)) for x in obs])  # (batch, 4)


def _scaled(obs, low, high):
    return (np.clip(obs, low, high) - low) / (high - low)  # in [0, 1]


_DISCRETIZE_MISTAKES = (
    Mistake(
        "buckets_off_by_one",
        "your buckets are off by one: with b buckets of equal "
        "width, x falls into floor(b * (x - low) / (high - low)), clipped to b - 1",
        lambda obs, low, high, b: np.minimum(
            (_scaled(obs, low, high) * (b - 1)).astype(int), b - 1
        ),
    ),
    Mistake(
        "top_edge",
        "an observation at (or beyond) high gets bucket b, one past the "
        "last: clip the index to b - 1",
        lambda obs, low, high, b: (_scaled(obs, low, high) * b).astype(int),
    ),
    Mistake(
        "no_clipping",
        "observations outside [low, high] get buckets outside "
        "0 .. b-1: clip them to the bounds first",
        lambda obs, low, high, b: np.minimum(((obs - low) / (high - low) * b).astype(int), b - 1),
    ),
    Mistake(
        "tutorial_rounding",
        "you used the tutorial's round((b - 1) * scaling); this "
        "exercise uses equal-width buckets, floor(b * scaling) clipped to b - 1 "
        "(tinyrl.envs.DiscretizeObservation, as in Gymnasium)",
        lambda obs, low, high, b: np.rint(_scaled(obs, low, high) * (b - 1)).astype(int),
    ),
)


# -- the training loop on the cliff world --------------------------------------------------
START = 36  # GridWorld(layout="cliff").start_state: the bottom left cell


def cliff_run(f, episodes, alpha, gamma, epsilon, seed):
    """Train ``f`` on the cliff world, ``GridWorld(layout="cliff")`` (38 states: the 4 x 12
    cells less the 10 of the cliff), as the notebook's check does; return (Q, the return
    of the greedy path from the start, max_a Q*(start, a) = -(1 + gamma + ... + gamma^12)).

    Episodes are truncated after 100 steps, so a loop whose updates run away still ends.
    """
    from tinyrl.envs import GridWorld, TimeLimit

    def make():
        return TimeLimit(GridWorld(layout="cliff"), max_episode_steps=100)

    Q = np.asarray(
        f(make(), episodes=episodes, alpha=alpha, gamma=gamma, epsilon=epsilon, seed=seed),
        dtype=float,
    )
    env, total = make(), 0.0
    state, _ = env.reset(seed=0)
    if Q.shape == (38, 4) and np.all(np.isfinite(Q)):
        for _ in range(100):
            state, reward, terminated, truncated, _ = env.step(int(np.argmax(Q[state])))
            total += reward
            if terminated or truncated:
                break
    return Q, total, -float(sum(gamma**k for k in range(13)))


def loop_inputs(rng):
    """100 episodes, alpha 0.4-0.6, epsilon 0.1, gamma 0.9-0.97: far enough from 1 that a
    loop without the discount learns other values (-13 at the start), close enough that
    SARSA's cautious values stay clearly below Q-learning's."""
    return (
        100,
        float(rng.uniform(0.4, 0.6)),
        float(rng.uniform(0.9, 0.97)),
        0.1,
        int(rng.integers(2**31)),
    )


def _trained_q(agent_class, env, episodes, alpha, gamma, epsilon, seed):
    """The Q table of ``agent_class`` (QLearning or Sarsa) after ``train``'s episodes."""
    agent = agent_class(
        env.observation_space,
        env.action_space,
        alpha=alpha,
        gamma=gamma,
        epsilon=epsilon,
        initial_q=0.0,
        seed=seed,
    )
    train(env, agent, episodes=episodes, seed=seed, verbose=0)
    return agent.Q


def ref_q_learning(env, *, episodes, alpha, gamma, epsilon, seed):
    return _trained_q(QLearning, env, episodes, alpha, gamma, epsilon, seed)


def _sarsa_loop(env, *, episodes, alpha, gamma, epsilon, seed):
    from tinyrl.agents import Sarsa

    return _trained_q(Sarsa, env, episodes, alpha, gamma, epsilon, seed)


def _undiscounted_loop(env, *, episodes, alpha, gamma, epsilon, seed):
    return ref_q_learning(
        env, episodes=episodes, alpha=alpha, gamma=1.0, epsilon=epsilon, seed=seed
    )


def _what_was_learned(Q, greedy_return, best):
    """ "optimal" (Q-learning), "undiscounted" (the values of gamma = 1), "cautious" (SARSA:
    the values of the epsilon-greedy policy, below the optimal ones) or "other"."""
    at_start = float(np.max(Q[START]))
    if greedy_return == -13 and abs(at_start - best) < 0.25:
        return "optimal"
    if greedy_return == -13 and abs(at_start + 13) < 0.25:
        return "undiscounted"
    if -100 < at_start < best - 0.5:
        return "cautious"
    return "other"


def learned_like(output, expected):
    """Same kind of result: Q-learning's optimal values, SARSA-like cautious ones, or else."""
    Q, greedy_return, best = output
    if np.shape(Q) != (38, 4):
        return (
            f"Q has shape {np.shape(Q)}; expected (n_states, n_actions) = (38, 4): the "
            f"cliff world's states are its 48 cells less the 10 of the cliff"
        )
    if not np.all(np.isfinite(Q)):
        return "Q contains NaN or inf"
    got, want = _what_was_learned(Q, greedy_return, best), _what_was_learned(*expected)
    if got == want:
        return None
    return (
        f"after training, the greedy path from the start returns {greedy_return:g} and "
        f"max_a Q(start, a) = {np.max(Q[START]):.3g}; Q-learning with these settings finds "
        f"the shortest path along the cliff edge, worth -(1 + gamma + ... + gamma^12) = "
        f"{best:.3g} from the start"
    )


# -- how a failing case is shown: the calls a student would make ---------------------------
FREQUENCIES = """rng = np.random.default_rng(seed)
actions = [epsilon_greedy(q_values.copy(), epsilon, rng) for _ in range(5000)]
np.bincount(actions, minlength=len(q_values)) / 5000  # how often each action came out"""
UPDATES = """for i in range(len(states)):  # the transitions in order, on one table
    Q = q_learning_update(Q, int(states[i]), int(actions[i]), float(rewards[i]),
                          int(next_states[i]), bool(terminated[i]), alpha, gamma)
Q"""
CLIFF = """from tinyrl.envs import GridWorld, TimeLimit

env = TimeLimit(GridWorld(layout="cliff"), max_episode_steps=100)
Q = q_learning(env, episodes=episodes, alpha=alpha, gamma=gamma, epsilon=epsilon, seed=seed)
np.max(Q[env.unwrapped.start_state])  # Q-learning: -(1 + gamma + ... + gamma^12)"""


EXERCISE = Exercise(
    id="05",
    title="Q-learning: epsilon-greedy, the update, the discretiser, the training loop",
    # a student's code may use tinyrl.envs, but not its discretiser or tinyrl's agents
    references=("tinyrl.agents", "tinyrl.envs.observation_wrappers"),
    allowed=("tinyrl.envs",),  # loads observation_wrappers too: that one is only flagged
    checks=(
        Check(
            "epsilon_greedy",
            "epsilon_greedy",
            2,
            epsilon_greedy_inputs,
            ref_epsilon_greedy,
            description="action frequencies: random with prob. epsilon, ties broken at random",
            call=action_frequencies,
            compare=allclose(rtol=0, atol=FREQUENCY_TOL),
            template=FREQUENCIES,
            mistakes=(
                Mistake(
                    "never_explores",
                    "your policy never explores: with "
                    "probability epsilon it must take a uniformly random action",
                    _eg_never_explores,
                ),
                Mistake(
                    "ties_to_first",
                    "ties always go to the first best action (np.argmax); break them at random",
                    _eg_first_of_ties,
                ),
                Mistake(
                    "explores_non_greedy",
                    "your policy explores only among the "
                    "actions that are not best: with probability epsilon the "
                    "action is uniformly random among all of them, the best "
                    "included",
                    _eg_explores_non_greedy,
                ),
            ),
        ),
        Check(
            "q_learning_update",
            "q_learning_update",
            3,
            update_inputs,
            ref_update,
            description="Q(s,a) += alpha [r + gamma max Q(s',.) - Q(s,a)]; r alone if terminated",
            call=apply_updates,
            mistakes=_UPDATE_MISTAKES,
            mutable=("Q",),  # in place, or returned
            template=UPDATES,
        ),
        Check(
            "discretize",
            "discretize",
            2,
            discretize_inputs,
            ref_discretize,
            description="equal-width buckets, clipped to the bounds",
            compare=allclose(rtol=0, atol=0),
            mistakes=_DISCRETIZE_MISTAKES,
        ),
        Check(
            "q_learning",
            "q_learning",
            3,
            loop_inputs,
            ref_q_learning,
            description="the training loop learns the optimal cliff path (gamma < 1)",
            cases=2,
            call=cliff_run,
            compare=learned_like,
            template=CLIFF,
            mistakes=(
                Mistake(
                    "sarsa_target",
                    "your loop bootstraps from Q(s', a') of the "
                    "action it takes next (SARSA's on-policy target, which learns "
                    "the cautious values of the epsilon-greedy policy); Q-learning "
                    "bootstraps from max_a' Q(s', a')",
                    _sarsa_loop,
                ),
                Mistake(
                    "loop_no_discount",
                    "your loop learns the values of gamma = 1: pass gamma on to the update",
                    _undiscounted_loop,
                ),
            ),
        ),
    ),
)
