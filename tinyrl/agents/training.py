"""The training loop every tinyrl agent shares: ``train``, ``evaluate`` and their results.

The agent-environment loop of the lectures, written once:

    obs = env.reset()
    repeat:  a = agent.act(obs);  obs', r, terminated, truncated = env.step(a)
             agent.observe(obs, a, r, obs', terminated, truncated);  obs = obs'

The agent protocol
------------------
``train`` knows nothing about the algorithm; any object with these members is an agent:

``agent.act(obs, explore=True) -> int``
    The action to take in ``obs``; ``explore=False`` asks for the greedy policy.
``agent.observe(obs, action, reward, next_obs, terminated, truncated) -> dict``
    One learning step from one transition. Returns the scalars to log (``{"td_error": ...}``,
    ``{"loss": ...}``, or ``{}``); ``train`` averages each one over the episode.
    ``terminated`` means the MDP reached a terminal state (no bootstrapping from
    ``next_obs``); ``truncated`` means a time limit cut the episode (``next_obs`` still has a
    value, so targets bootstrap from it). The agent counts episodes itself: an episode ends
    when ``observe`` sees ``terminated or truncated``.
``agent.epsilon`` (optional)
    The current exploration rate (a float), logged once per episode. An agent without one
    (a policy-gradient agent samples from its policy instead) is logged as NaN, and the
    progress bar leaves it out.

Agents that learn from a batch of environments (REINFORCE, PPO) also have ``act_batch`` and
``observe_batch`` and are driven by :func:`tinyrl.agents.vector_training.train_vector`; see
that module. They follow this protocol too, on one env, as a batch of one.

Agents whose update needs the *next* action (SARSA) choose it inside ``observe`` and return
that same action from the next ``act(next_obs, explore=True)``; ``train`` always calls
``act`` on the ``next_obs`` it just passed to ``observe``, so it needs no special case.

Seeding: ``train(..., seed=s)`` seeds ``env.action_space`` with ``s`` and calls
``env.reset(seed=s)`` for the first episode and ``env.reset()`` after, so with a seeded agent
the whole run is reproducible bit for bit. Evaluations start from ``eval_env.reset(seed=s + 1)``
every time, so all evaluation points see the same start states.

>>> from tinyrl.agents import QLearning
>>> from tinyrl.envs import make
>>> env = make("GridWorld-v0", layout="4x3")
>>> agent = QLearning(env.observation_space, env.action_space, epsilon=0.2, seed=0)
>>> history = train(env, agent, episodes=50, seed=0, verbose=0)
>>> history.returns.shape, int(history.lengths.sum()) == history.total_steps
((50,), True)
>>> evaluate(env, agent, n_episodes=5, seed=0, max_steps=100).returns.shape
(5,)
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

import numpy as np
from tqdm import tqdm  # a text bar: it renders offline and in a saved notebook

from tinyrl._checks import ArgumentTypeError, check_choice, check_int, fail
from tinyrl.agents.history import EpisodeEnd, Evaluation, History

__all__ = ["train", "evaluate", "as_policy", "History", "Evaluation", "EpisodeEnd"]


def as_policy(policy) -> Callable:
    """obs -> action, from an agent (its greedy ``act``) or from a plain callable."""
    if hasattr(policy, "act"):
        return lambda obs: policy.act(obs, explore=False)
    if callable(policy):
        return policy
    # kept as it was: tests/plot/test_animation.py (tinyrl.plot's) matches this wording
    raise ArgumentTypeError(
        f"policy must be an agent with act(obs, explore=False) or a callable "
        f"obs -> action, got {type(policy).__name__}"
    )


def evaluate(
    env, policy, n_episodes: int = 100, seed: int | None = 0, max_steps: int | None = 10_000
) -> Evaluation:
    """Run a greedy policy for ``n_episodes`` episodes and collect the returns. Nothing learns.

    Parameters
    ----------
    env : Gymnasium-API environment (tinyrl's or gymnasium's)
    policy : agent or callable
        An agent is asked ``act(obs, explore=False)``; a callable is called as ``policy(obs)``.
    n_episodes : int
    seed : int or None
        The first ``env.reset`` gets ``seed``, the following ones ``None``; the same seed gives
        the same start states.
    max_steps : int or None, default 10 000
        Cut an episode after this many steps: a greedy policy that walks into a wall of an
        env without a time limit (GridWorld) would otherwise never stop. ``None``: rely on
        the env's own limit.

    Returns
    -------
    Evaluation
        ``returns`` and ``lengths`` of shape (n_episodes,), ``mean`` and ``std``.
    """
    n_episodes = check_int("n_episodes", n_episodes, low=1)
    seed = check_int("seed", seed, low=0, allow_none=True)
    max_steps = check_int("max_steps", max_steps, low=1, allow_none=True)
    act = as_policy(policy)
    returns = np.zeros(n_episodes)
    lengths = np.zeros(n_episodes, dtype=np.int64)
    for i in range(n_episodes):
        obs, _ = env.reset(seed=seed if i == 0 else None)
        done = False
        while not done:
            obs, reward, terminated, truncated, _ = env.step(act(obs))
            returns[i] += reward
            lengths[i] += 1
            done = terminated or truncated or (max_steps is not None and lengths[i] >= max_steps)
    return Evaluation(returns=returns, lengths=lengths)


def check_agent(agent, methods=("act", "observe")):
    missing = [name for name in methods if not callable(getattr(agent, name, None))]
    if missing:
        signatures = {
            "act": "act(obs, explore)",
            "observe": "observe(obs, action, reward, next_obs, terminated, truncated)",
            "act_batch": "act_batch(obs, explore)",
            "observe_batch": "observe_batch(obs, actions, rewards, next_obs, terminated, "
            "truncated)",
        }
        raise ArgumentTypeError(
            f"agent: expected an object with {' and '.join(signatures[m] for m in methods)}, "
            f"got {type(agent).__name__}, which lacks {missing}"
        )


def epsilon_of(agent) -> float:
    """``agent.epsilon`` as a float, or NaN for an agent that has none (protocol above)."""
    epsilon = getattr(agent, "epsilon", None)
    return math.nan if epsilon is None else float(epsilon)


def _postfix(history: History, epsilon: float, means: dict[str, float]) -> dict[str, str]:
    shown = {"return": f"{history.recent_return(100):.4g}"}
    if not math.isnan(epsilon):
        shown["eps"] = f"{epsilon:.3g}"
    shown.update({k: f"{v:.3g}" for k, v in means.items()})
    return shown


def check_loop_options(callbacks, verbose, eval_env, eval_every, eval_episodes) -> tuple:
    """The checks ``train`` and ``train_vector`` share; returns the callbacks as a tuple."""
    eval_every = check_int("eval_every", eval_every, low=1, allow_none=True)
    check_int("eval_episodes", eval_episodes, low=1)
    if eval_every is not None and eval_env is None:
        raise ValueError(
            "eval_every needs eval_env: a separate environment to evaluate on "
            "(evaluating on env itself would reseed its episodes); got eval_env=None"
        )
    callbacks = (callbacks,) if callable(callbacks) else tuple(callbacks)
    for cb in callbacks:
        if not callable(cb):
            fail("callbacks", "callables", cb, error=ArgumentTypeError)
    check_choice("verbose", verbose, (0, 1))
    return callbacks


class ProgressBar:
    """The tqdm text bar of a training loop, refreshed at most five times a second."""

    def __init__(self, total: int, unit: str, verbose: int):
        self.verbose = verbose
        self.bar = tqdm(total=total, disable=not verbose, unit=unit, dynamic_ncols=True)
        self.last_shown = time.perf_counter()

    def update(self, n: int) -> None:
        self.bar.update(n)

    def show(self, history: History, epsilon: float, means: dict, force: bool = False) -> None:
        if self.verbose and (time.perf_counter() - self.last_shown > 0.2 or force):
            self.bar.set_postfix(_postfix(history, epsilon, means), refresh=False)
            self.last_shown = time.perf_counter()

    def close(self) -> None:
        self.bar.close()


def train(
    env,
    agent,
    *,
    episodes: int | None = None,
    total_steps: int | None = None,
    seed: int | None = None,
    callbacks=(),
    verbose: int = 1,
    eval_env=None,
    eval_every: int | None = None,
    eval_episodes: int = 10,
) -> History:
    """Let ``agent`` learn on ``env`` for a number of episodes or of environment steps.

    Parameters
    ----------
    env : Gymnasium-API environment (tinyrl's or gymnasium's)
    agent : object following the agent protocol (module docstring)
    episodes : int, optional
        Stop after this many finished episodes.
    total_steps : int, optional
        Stop after this many environment steps, even in the middle of an episode (an
        unfinished episode is not recorded). Give ``episodes``, ``total_steps`` or both
        (training stops at whichever comes first).
    seed : int or None
        Seeds the first ``env.reset`` and ``env.action_space`` (module docstring).
    callbacks : callable or sequence of callables
        Each is called as ``callback(EpisodeEnd(...))`` after every episode; returning
        ``True`` stops training.
    verbose : int
        1 shows a tqdm text progress bar with the mean return of the last 100 episodes,
        epsilon and the agent's scalars; 0 shows nothing (graded cells: tqdm writes to stderr).
    eval_env : environment, optional
        A separate environment for periodic greedy evaluation.
    eval_every : int, optional
        Evaluate every this many environment steps (needs ``eval_env``).
    eval_episodes : int
        Episodes per evaluation.

    Returns
    -------
    History
    """
    check_agent(agent)
    episodes = check_int("episodes", episodes, low=1, allow_none=True)
    total_steps = check_int("total_steps", total_steps, low=1, allow_none=True)
    if episodes is None and total_steps is None:
        raise ValueError("give episodes=... or total_steps=... (or both), got neither")
    callbacks = check_loop_options(callbacks, verbose, eval_env, eval_every, eval_episodes)
    seed = check_int("seed", seed, low=0, allow_none=True)
    if seed is not None and hasattr(env.action_space, "seed"):
        env.action_space.seed(seed)
    eval_seed = None if seed is None else seed + 1

    history = History()

    def maybe_evaluate(step: int):  # called after every environment step
        if eval_every is not None and step % eval_every == 0:
            history._add_evaluation(step, evaluate(eval_env, agent, eval_episodes, eval_seed))

    start = time.perf_counter()
    bar = ProgressBar(
        episodes if episodes is not None else total_steps,
        "episode" if episodes is not None else "step",
        verbose,
    )
    steps, reset_seed, stop = 0, seed, False
    try:  # a KeyboardInterrupt in a notebook still closes the bar
        while not stop:
            obs, _ = env.reset(seed=reset_seed)
            reset_seed = None
            epsilon = epsilon_of(agent)
            budget = math.inf if total_steps is None else total_steps - steps
            ep_return, length, means, finished = _play_episode(
                env, agent, obs, steps, budget, maybe_evaluate
            )
            steps += length
            if episodes is None:
                bar.update(length)
            if not finished:
                break  # the step budget ran out mid-episode: nothing to record
            history._add_episode(ep_return, length, epsilon, means)
            history.total_steps = steps
            event = EpisodeEnd(history.episodes - 1, ep_return, length, steps, history, agent, env)
            stop = any([bool(cb(event)) for cb in callbacks])  # a list: every callback runs
            if episodes is not None:
                bar.update(1)
                stop = stop or history.episodes >= episodes
            stop = stop or (total_steps is not None and steps >= total_steps)
            bar.show(history, epsilon_of(agent), means, force=stop)
    finally:
        bar.close()
        history.total_steps = steps
        history.wall_time = time.perf_counter() - start
    return history


def _play_episode(env, agent, obs, steps: int, budget: float, after_step: Callable):
    """One episode from ``obs``, learning at every step; at most ``budget`` steps.

    Returns (return, length, per-episode means of the agent's scalars, finished), where
    ``finished`` is False when the budget ran out before the episode ended.
    """
    act, observe, step = agent.act, agent.observe, env.step  # bound once: the loop is hot
    ep_return, length, sums, counts = 0.0, 0, {}, {}
    done = False
    while not done and length < budget:
        action = act(obs, explore=True)
        next_obs, reward, terminated, truncated, _ = step(action)
        logs = observe(obs, action, reward, next_obs, terminated, truncated)
        for key, value in (logs or {}).items():
            sums[key] = sums.get(key, 0.0) + float(value)
            counts[key] = counts.get(key, 0) + 1
        ep_return += float(reward)
        length += 1
        obs = next_obs
        done = terminated or truncated
        after_step(steps + length)
    return ep_return, length, {key: sums[key] / counts[key] for key in sums}, done
