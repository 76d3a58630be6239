"""The training loop of agents that learn from many environments at once: ``train_vector``.

Policy-gradient agents (REINFORCE, PPO) collect thousands of moves before one update, and
collect them fastest from a *vector* of environments stepped together (the lecture's
parallel actors). The loop is the one of :func:`tinyrl.agents.train`, one row per copy:

    obs = envs.reset(seed)                                 # (num_envs, *obs_shape)
    repeat:  a = agent.act_batch(obs)                      # (num_envs,) or (num_envs, act_dim)
             obs', r, terminated, truncated = envs.step(a)
             agent.observe_batch(obs, a, r, obs'', terminated, truncated);  obs = obs'

where ``obs''`` is ``obs'`` except in the rows whose episode ended at this step: there it is
the episode's *last* observation (Gymnasium's ``info["final_obs"]``), so every row is a real
transition and a ``truncated`` row can bootstrap from it, while ``obs'`` already holds the
first observation of the copy's next episode.

The batch-agent protocol
------------------------
``agent.act_batch(obs, explore=True) -> actions``
    obs of shape (num_envs, *obs_shape); actions of shape (num_envs,) (``Discrete``) or
    (num_envs, act_dim) (``Box``).
``agent.observe_batch(obs, actions, rewards, next_obs, terminated, truncated) -> dict``
    One vector step; rewards, terminated and truncated of shape (num_envs,). The rows of a
    copy arrive in time order, so the agent can keep one trajectory per copy. An agent that
    learns in batches stores the step (copying the arrays: an env may reuse its buffers) and
    returns ``{}`` until its batch is full, then updates and returns the update's scalars
    (``{"loss": ..., "entropy": ...}``).

Such an agent also follows :mod:`tinyrl.agents.training`'s protocol (``act``/``observe`` on
one env, a batch of one), so ``train`` and ``evaluate`` work with it too.

The vector env must reset finished copies in the *same* step (autoreset mode
``SAME_STEP``): :func:`make_vector_env` builds one from tinyrl's or Gymnasium's envs; a
native batched env sets ``metadata["autoreset_mode"]`` to ``SAME_STEP`` and puts last
observations in ``info["final_obs"]`` with the mask ``info["_final_obs"]``.

Seeding: ``envs.reset(seed=s)`` once (copy i gets ``s + i``); ``total_steps`` counts the
environment steps of all copies (``num_envs`` per vector step), as Stable-Baselines3 does.

>>> from tinyrl.agents.vector_training import make_vector_env
>>> envs = make_vector_env("CartPole-v1", 3)
>>> envs.num_envs, envs.metadata["autoreset_mode"].value
(3, 'SameStep')
"""

from __future__ import annotations

import time

import numpy as np

from tinyrl._checks import check_choice, check_int, fail
from tinyrl.agents.history import EpisodeEnd, History
from tinyrl.agents.training import (
    ProgressBar,
    check_agent,
    check_loop_options,
    epsilon_of,
    evaluate,
)

__all__ = ["train_vector", "make_vector_env"]

SAME_STEP = "SameStep"  # the value of tinyrl's and Gymnasium's AutoresetMode.SAME_STEP


def make_vector_env(env_id: str, num_envs: int, *, backend: str = "tinyrl", **kwargs):
    """``num_envs`` copies of an env in one vector env that resets copies in the same step.

    Parameters
    ----------
    env_id : str
        A tinyrl id (``"CartPole-v1"``) for ``backend="tinyrl"``; a Gymnasium id
        (``"Pendulum-v1"``, or ``"tinyrl/RaceTrack-v0"`` for tinyrl's envs) for the others.
    num_envs : int
    backend : {"tinyrl", "sync", "async"}
        ``"tinyrl"``: :class:`tinyrl.envs.SyncVectorEnv` (copies stepped in this process);
        ``"sync"``: Gymnasium's ``SyncVectorEnv``; ``"async"``: Gymnasium's
        ``AsyncVectorEnv``, one process per copy (the parallel actors).
    **kwargs
        Passed to every copy's ``make``.

    Returns
    -------
    vector env with ``metadata["autoreset_mode"]`` SAME_STEP, not yet reset.
    """
    num_envs = check_int("num_envs", num_envs, low=1)
    check_choice("backend", backend, ("tinyrl", "sync", "async"))
    if backend == "tinyrl":
        from tinyrl.envs import AutoresetMode, SyncVectorEnv, make

        return SyncVectorEnv(
            [lambda: make(env_id, **kwargs) for _ in range(num_envs)],
            autoreset_mode=AutoresetMode.SAME_STEP,
        )
    try:
        import gymnasium
    except ImportError as error:
        raise ModuleNotFoundError(
            f'backend: "{backend}" is Gymnasium\'s vector env and needs gymnasium '
            f'(pip install ".[gym]" from a clone); backend="tinyrl" needs nothing more'
        ) from error
    if env_id.startswith("tinyrl/"):  # gymnasium imports the plugin named before the ":"
        env_id = "tinyrl.gym:" + env_id
    fns = [lambda: gymnasium.make(env_id, **kwargs) for _ in range(num_envs)]
    vector = {"sync": gymnasium.vector.SyncVectorEnv, "async": gymnasium.vector.AsyncVectorEnv}
    return vector[backend](fns, autoreset_mode=gymnasium.vector.AutoresetMode.SAME_STEP)


def _check_vector_env(envs) -> int:
    num_envs = getattr(envs, "num_envs", None)
    if not isinstance(num_envs, int) or not callable(getattr(envs, "step", None)):
        fail("envs", "a vector env (num_envs, reset, step)", envs, error=TypeError)
    mode = getattr(envs, "metadata", {}).get("autoreset_mode")
    if getattr(mode, "value", mode) != SAME_STEP:
        raise ValueError(
            f"envs: expected a vector env with autoreset_mode SAME_STEP (finished copies reset "
            f"in the same step, last observation in info['final_obs']; make_vector_env builds "
            f"one), got autoreset_mode {getattr(mode, 'value', mode)!r}"
        )
    return num_envs


def transition_next_obs(next_obs: np.ndarray, done: np.ndarray, info: dict) -> np.ndarray:
    """``next_obs`` with each finished row replaced by its episode's last observation.

    next_obs of shape (num_envs, *obs_shape); done (num_envs,) bool. Rows not done are
    returned as they are; the array is copied only when some row ended.
    """
    if not done.any():
        return next_obs
    final_obs, has_final = info.get("final_obs"), info.get("_final_obs")
    if final_obs is None or has_final is None or not np.all(np.asarray(has_final)[done]):
        raise ValueError(
            f"envs: copies {np.flatnonzero(done).tolist()} ended, but info['final_obs'] "
            f"does not hold their last observations (a SAME_STEP vector env must put them "
            f"there), got info keys {sorted(info)}"
        )
    result = np.array(next_obs, copy=True)
    for i in np.flatnonzero(done):
        result[i] = final_obs[i]
    return result


def train_vector(
    envs,
    agent,
    *,
    total_steps: int,
    seed: int | None = None,
    callbacks=(),
    verbose: int = 1,
    eval_env=None,
    eval_every: int | None = None,
    eval_episodes: int = 10,
) -> History:
    """Let a batch agent learn on a vector env for ``total_steps`` environment steps.

    Parameters
    ----------
    envs : vector env (SAME_STEP autoreset; see the module docstring)
    agent : object with ``act_batch`` and ``observe_batch`` (the batch-agent protocol)
    total_steps : int
        Environment steps over all copies; training stops at the first vector step that
        reaches it (so up to ``num_envs - 1`` more).
    seed : int or None
        ``envs.reset(seed=seed)``: copy i gets ``seed + i``.
    callbacks : callable or sequence of callables
        Each is called as ``callback(EpisodeEnd(...))`` after every finished episode (of any
        copy); returning ``True`` stops training after this vector step.
    verbose : int
        1 shows a progress bar over the steps; 0 shows nothing.
    eval_env : environment, optional
        A single env for periodic greedy evaluation (``agent.act(obs, explore=False)``).
    eval_every : int, optional
        Evaluate whenever the step count passes a multiple of this (needs ``eval_env``).
    eval_episodes : int

    Returns
    -------
    History
        One entry per finished episode, in the order they ended; each agent scalar is
        averaged over the vector steps since the previous episode end.
    """
    check_agent(agent, ("act_batch", "observe_batch"))
    num_envs = _check_vector_env(envs)
    total_steps = check_int("total_steps", total_steps, low=1)
    callbacks = check_loop_options(callbacks, verbose, eval_env, eval_every, eval_episodes)
    seed = check_int("seed", seed, low=0, allow_none=True)
    eval_seed = None if seed is None else seed + 1

    history = History()
    ep_returns = np.zeros(num_envs)  # (num_envs,) return so far of each copy's episode
    ep_lengths = np.zeros(num_envs, dtype=np.int64)
    ep_epsilons = np.full(num_envs, epsilon_of(agent))  # epsilon at each episode's start
    sums: dict[str, float] = {}
    counts: dict[str, int] = {}
    act, observe, step = agent.act_batch, agent.observe_batch, envs.step  # the loop is hot
    start = time.perf_counter()
    bar = ProgressBar(total_steps, "step", verbose)
    steps, stop = 0, False
    try:
        obs, _ = envs.reset(seed=seed)
        while not stop and steps < total_steps:
            actions = act(obs, explore=True)
            next_obs, rewards, terminated, truncated, info = step(actions)
            rewards = np.asarray(rewards, dtype=np.float64)
            terminated, truncated = np.asarray(terminated, bool), np.asarray(truncated, bool)
            if rewards.shape != (num_envs,):
                fail("envs", f"rewards of shape ({num_envs},) from step", rewards.shape)
            done = terminated | truncated
            logs = observe(
                obs,
                actions,
                rewards,
                transition_next_obs(next_obs, done, info),
                terminated,
                truncated,
            )
            for key, value in (logs or {}).items():
                sums[key] = sums.get(key, 0.0) + float(value)
                counts[key] = counts.get(key, 0) + 1
            ep_returns += rewards
            ep_lengths += 1
            previous, steps = steps, steps + num_envs
            bar.update(num_envs)
            means = {key: sums[key] / counts[key] for key in sums}
            for i in np.flatnonzero(done):
                history._add_episode(
                    float(ep_returns[i]), int(ep_lengths[i]), float(ep_epsilons[i]), means
                )
                history.total_steps = steps
                event = EpisodeEnd(
                    history.episodes - 1, float(ep_returns[i]), int(ep_lengths[i]), steps,
                    history, agent, envs,
                )  # fmt: skip
                stop = any([bool(cb(event)) for cb in callbacks]) or stop  # every callback runs
                ep_returns[i], ep_lengths[i], ep_epsilons[i] = 0.0, 0, epsilon_of(agent)
            if done.any():
                sums, counts = {}, {}
            if eval_every is not None and steps // eval_every > previous // eval_every:
                history._add_evaluation(steps, evaluate(eval_env, agent, eval_episodes, eval_seed))
            bar.show(history, epsilon_of(agent), means, force=stop or steps >= total_steps)
            obs = next_obs
    finally:
        bar.close()
        history.total_steps = steps
        history.wall_time = time.perf_counter() - start
    return history
