"""A complete DQN job, as ``tinyrl train dqn CartPole-v1`` runs it: train, evaluate, save.

:func:`train_dqn` makes the environment, trains a :class:`~tinyrl.agents.dqn.DQN` with the
shared :func:`~tinyrl.agents.training.train` loop (progress bar, an evaluation every
``eval_every`` steps), stops early once an evaluation reaches the environment's
``reward_threshold`` (475 for CartPole-v1) and 100 greedy episodes confirm it, and saves
the model. DQN's learning curve is not monotone, so stopping when solved keeps a network
that is known to solve the task. The command line only parses its arguments and draws the
curve.
"""

from __future__ import annotations

import pathlib
import time
from dataclasses import dataclass

from tinyrl.agents.checkpoints import KeepBest
from tinyrl.agents.dqn import DQN
from tinyrl.agents.presets import PRESETS, Preset
from tinyrl.agents.training import Evaluation, History, evaluate, train

__all__ = ["DQNRun", "train_dqn", "DEFAULT_STEPS"]

DEFAULT_STEPS = Preset().steps  # 50,000 environment steps; the benchmark's budget for CartPole-v1


@dataclass
class DQNRun:
    """What :func:`train_dqn` returns.

    Attributes
    ----------
    agent : DQN
    history : History
        Per-episode returns, losses and the periodic evaluations.
    evaluation : Evaluation
        The final greedy evaluation (``evaluation.mean`` over ``len(evaluation.returns)``).
    threshold : float or None
        The environment's ``reward_threshold`` (solved when the final mean reaches it).
    train_time : float
        Seconds of training (periodic evaluations included).
    model_path : pathlib.Path or None
    """

    agent: DQN
    history: History
    evaluation: Evaluation
    threshold: float | None
    train_time: float
    model_path: pathlib.Path | None
    score: object = None  # a HighwayScore for Highway-v0 (the lecture's protocol), else None
    checkpoints: KeepBest | None = None  # the checkpoint selection, when the preset has one

    @property
    def solved(self) -> bool:
        return self.threshold is not None and self.evaluation.mean >= self.threshold

    def summary(self, env_id: str) -> str:
        """The one-line result the command prints."""
        e = self.evaluation
        verdict = (
            ""
            if self.threshold is None
            else f" -> {'SOLVED' if self.solved else 'not solved'} (threshold {self.threshold:g})"
        )
        score = (
            ""
            if self.score is None
            else f"; score {self.score.median:.2f} mph (median of {len(self.score.speeds)} "
            f"runs of {self.score.minutes:g} simulated minutes)"
        )
        keep = self.checkpoints
        if keep is not None and keep.best_steps is not None:
            score += (
                f"; kept the checkpoint at {keep.best_steps:,} steps (validation score "
                f"{keep.best_score:.2f}, best of {len(keep.scores)})"
            )
        return (
            f"{env_id}: mean return {e.mean:.1f} +- {e.std:.1f} over {len(e.returns)} greedy "
            f"episodes after {self.history.total_steps:,} steps "
            f"({self.agent.updates:,} gradient steps, {self.train_time:.0f} s){verdict}{score}"
        )


def _make(env_id, env_kwargs):
    from tinyrl.envs import make

    return make(env_id, **(env_kwargs or {}))


def train_dqn(
    env_id: str = "CartPole-v1",
    *,
    steps: int | None = None,
    seed: int = 0,
    out=None,
    verbose: int = 1,
    eval_every: int | None = None,
    eval_episodes: int | None = None,
    final_episodes: int | None = None,
    stop_at_threshold: bool = True,
    env_kwargs=None,
    **hyperparameters,
) -> DQNRun:
    """Train a DQN on a registered tinyrl environment, evaluate it and save it.

    Parameters
    ----------
    env_id : str
        A ``tinyrl.envs.make`` id with Box observations and Discrete actions.
    steps : int, optional
        Budget of environment steps (``DEFAULT_STEPS``, or the env's preset's).
    seed : int
        Seeds the agent, the training episodes and (with ``seed + 1``) the evaluations.
    out : str or path, optional
        Directory to write ``model.npz`` into (created if needed); ``None`` saves nothing.
    verbose : int
        1: a progress bar with the recent return, epsilon and the loss; 0: silent.
    eval_every, eval_episodes : int, optional
        A greedy evaluation of ``eval_episodes`` episodes every ``eval_every`` steps
        (default 10 every 1,000).
    final_episodes : int, optional
        Episodes of the final evaluation (seeded with ``seed + 1000``, unseen starts; 100).
    stop_at_threshold : bool
        When a periodic evaluation reaches ``reward_threshold``, run the final evaluation;
        stop if it confirms the threshold (its result is then the final evaluation).
    env_kwargs : dict, optional
        Passed to ``make``.
    **hyperparameters
        Fields of :class:`~tinyrl.agents.dqn.DQNConfig`.

    An env with a row in :data:`tinyrl.agents.presets.PRESETS` (``Highway-v0``) takes its
    defaults for all of these from it; arguments given here win.

    Returns
    -------
    DQNRun
    """
    preset = PRESETS.get(env_id, Preset())
    steps = preset.steps if steps is None else steps
    eval_every = preset.eval_every if eval_every is None else eval_every
    eval_episodes = preset.eval_episodes if eval_episodes is None else eval_episodes
    final_episodes = preset.final_episodes if final_episodes is None else final_episodes
    env_kwargs = {**preset.env_kwargs, **(env_kwargs or {})}
    hyperparameters = {**preset.hyperparameters, **hyperparameters}
    env, eval_env = _make(env_id, env_kwargs), _make(env_id, env_kwargs)
    threshold = getattr(getattr(env, "spec", None), "reward_threshold", None)
    agent = DQN(env.observation_space, env.action_space, seed=seed, **hyperparameters)

    state = {"checked": 0, "final": None}  # evaluations looked at; the confirming evaluation

    def solved(event) -> bool:
        """Stop once a periodic evaluation reaches the threshold and a final one confirms it."""
        evals = event.history.eval_returns
        if not stop_at_threshold or threshold is None or len(evals) == state["checked"]:
            return False
        state["checked"] = len(evals)
        if evals[-1] < threshold:
            return False
        result = evaluate(eval_env, agent, n_episodes=final_episodes, seed=seed + 1000)
        state["final"] = result if result.mean >= threshold else None
        return state["final"] is not None

    keep = None
    if preset.score == "highway" and preset.select_every:
        from tinyrl.envs.highway_score import evaluate_highway

        def validation_score(agent) -> float:  # roads seed + 3000..: neither training nor test
            runs, minutes = preset.select_runs, preset.select_minutes
            return evaluate_highway(agent, runs, minutes, seed=seed + 3000, **env_kwargs).median

        keep = KeepBest(validation_score, preset.select_every, start=preset.select_start)
    start = time.perf_counter()
    history = train(
        env,
        agent,
        total_steps=steps,
        seed=seed,
        verbose=verbose,
        callbacks=(solved,) if keep is None else (solved, keep),
        eval_env=eval_env,
        eval_every=eval_every,
        eval_episodes=eval_episodes,
    )
    train_time = time.perf_counter() - start
    if keep is not None:
        keep.restore(agent)
    evaluation = state["final"] or evaluate(
        eval_env, agent, n_episodes=final_episodes, seed=seed + 1000
    )
    model_path = None
    if out is not None:
        model_path = pathlib.Path(out) / "model.npz"
        model_path.parent.mkdir(parents=True, exist_ok=True)
        agent.save(model_path)
    score = None
    if preset.score == "highway":  # the lecture's protocol, on roads unseen in training
        from tinyrl.envs.highway_score import evaluate_highway

        score = evaluate_highway(
            agent, preset.score_runs, preset.score_minutes, seed=seed + 2000, **env_kwargs
        )
    return DQNRun(agent, history, evaluation, threshold, train_time, model_path, score, keep)
