"""A complete PPO job, as ``tinyrl train ppo Pendulum-v1`` runs it: train, evaluate, save.

:func:`train_ppo` builds a vector of ``num_envs`` copies of the environment (tinyrl's own
envs in tinyrl's vector env; any other id is Gymnasium's, in its ``SyncVectorEnv``, or in its
``AsyncVectorEnv`` with ``backend="async"``: one process per copy), trains a
:class:`~tinyrl.agents.ppo.PPO` on it with :func:`~tinyrl.agents.vector_training.train_vector`
(progress bar, an evaluation every ``eval_every`` steps), evaluates the final greedy policy
on unseen starts and saves the model. Where :data:`SELECTION` has an entry (Pendulum-v1),
the model kept is not the last one but the best of the checkpoints scored on validation
starts (:class:`~tinyrl.agents.checkpoints.KeepBest`), which the final evaluation never sees.
The preset follows the env id (:data:`PRESETS`): the Pendulum configuration for
``Pendulum-v1``, the defaults otherwise (:data:`PRESETS` says why not the thesis's for
``RaceTrack-v0``). The command line only parses its arguments and draws the curve.
"""

from __future__ import annotations

import pathlib
import time
from dataclasses import dataclass

from tinyrl._checks import check_bool
from tinyrl.agents.checkpoints import KeepBest
from tinyrl.agents.ppo import PPO, PPOConfig
from tinyrl.agents.training import Evaluation, History, evaluate
from tinyrl.agents.vector_training import make_vector_env, train_vector

__all__ = ["PPORun", "train_ppo", "make_env", "PRESETS", "SELECTION"]

# env id -> (preset, copies, default budget, training env kwargs, evaluation env kwargs)
PRESETS = {
    "Pendulum-v1": (PPOConfig.pendulum, 4, 200_000, {}, {}),
    # 16 cars on the seen tracks; the final evaluation drives the unseen ones. PPOConfig's
    # defaults, not the thesis's: with 30 gradient steps per 10,240 samples the thesis's
    # configuration had not learned to drive after 300k steps (note-16a.md), the defaults
    # lap unseen tracks after 150k. respawn="start": after a crash the next episode starts
    # at the start line (VectorRaceTrack's checkpoint respawn failed once, issue 16b).
    "RaceTrack-v0": (
        PPOConfig,
        16,
        150_000,
        {"track": "seen", "respawn": "start"},
        {"track": "unseen"},
    ),  # fmt: skip
}


# env id -> (every, start, episodes): a checkpoint every `every` steps from `start` on, scored
# by the greedy mean return of `episodes` validation episodes seeded seed + 3000.. (the final
# evaluation's are seed + 1000..). A guard against a late collapse: at gamma 0.9 (tuning
# seeds 0-4) the last network's test means were -164, -166, -196, -216, -218 and the kept
# checkpoints' -164, -166, -185, -168, -206; at the preset's 0.98 (fresh seeds 41-45) the
# kept checkpoint moved them by at most 6 points.
SELECTION = {"Pendulum-v1": (10_000, 60_000, 20)}


def _native_vector_env(env_id, num_envs, kwargs):
    """A batched tinyrl env for ``env_id`` (all copies in one set of NumPy operations), or None."""
    if env_id == "RaceTrack-v0":
        from tinyrl.envs import VectorRaceTrack

        return VectorRaceTrack(num_envs, **kwargs)
    return None


def is_tinyrl_id(env_id: str) -> bool:
    """True if ``env_id`` is registered in tinyrl (``"tinyrl/"`` prefix allowed)."""
    from tinyrl.envs import registry

    return env_id.removeprefix("tinyrl/") in registry


def make_env(env_id: str, **kwargs):
    """One env: tinyrl's ``make`` for a tinyrl id, else ``gymnasium.make`` (Pendulum-v1)."""
    if is_tinyrl_id(env_id):
        from tinyrl.envs import make

        return make(env_id.removeprefix("tinyrl/"), **kwargs)
    try:
        import gymnasium
    except ImportError as error:
        raise ValueError(
            f"make: {env_id!r} is not a tinyrl env, and gymnasium (for its own envs) is not "
            f'installed: pip install ".[gym]" from a clone'
        ) from error
    try:
        return gymnasium.make(env_id, **kwargs)
    except gymnasium.error.Error as error:
        raise ValueError(f"make: gymnasium cannot make {env_id!r}: {error}") from error


@dataclass
class PPORun:
    """What :func:`train_ppo` returns: the agent, its ``History``, the final greedy
    ``Evaluation`` (``final_episodes`` episodes from seed + 1000), seconds of training, the
    model's path (or None), seconds of the final evaluation and the checkpoint selection
    (a :class:`~tinyrl.agents.checkpoints.KeepBest`, or None without selection; the last
    network was kept if it is None or took no checkpoint, ``best_steps`` None)."""

    agent: PPO
    history: History
    evaluation: Evaluation
    train_time: float
    model_path: pathlib.Path | None
    eval_time: float = 0.0
    checkpoints: KeepBest | None = None

    def summary(self, env_id: str) -> str:
        """The one-line result the command prints."""
        e, a = self.evaluation, self.agent
        return (
            f"{env_id}: PPO mean return {e.mean:.1f} +- {e.std:.1f} over {len(e.returns)} greedy "
            f"episodes after {self.history.total_steps:,} steps "
            f"({self.history.total_steps // a.num_envs:,} steps of {a.num_envs} copies, "
            f"{a.updates} updates, {self.train_time:.0f} s; the evaluation "
            f"{self.eval_time:.0f} s){self._kept()}"
        )

    def _kept(self) -> str:
        keep = self.checkpoints
        if keep is None or keep.best_steps is None:
            return ""
        return (
            f"; the network kept is the checkpoint of {keep.best_steps:,} steps, best of "
            f"{len(keep.scores)} on validation starts (mean {keep.best_score:.1f})"
        )


def train_ppo(
    env_id: str = "Pendulum-v1",
    *,
    steps: int | None = None,
    seed: int = 0,
    num_envs: int | None = None,
    backend: str | None = None,
    out=None,
    verbose: int = 1,
    eval_every: int | None = None,
    eval_episodes: int = 5,
    final_episodes: int = 20,
    env_kwargs=None,
    config: PPOConfig | None = None,
    keep_best: bool = True,
    **hyperparameters,
) -> PPORun:
    """Train PPO on ``env_id`` from ``num_envs`` parallel copies, evaluate it and save it.

    Parameters
    ----------
    env_id : str
        A tinyrl id (``"RaceTrack-v0"``) or a Gymnasium one (``"Pendulum-v1"``); Box
        observations, Box or Discrete actions.
    steps : int, optional
        Environment steps over all copies (default: the preset's, else 100 000). The
        learning rate decays linearly to 0 over them.
    seed : int
        Seeds the agent and copy i's first reset (seed + i); evaluations use seed + 1 and
        (the final one) seed + 1000.
    num_envs : int, optional
        Copies stepped together (default: the preset's, else 4).
    backend : {"tinyrl", "sync", "async"}, optional
        Default "tinyrl" for a tinyrl id (RaceTrack-v0: the batched
        :class:`~tinyrl.envs.VectorRaceTrack`), else "sync"; "async" runs each copy in its
        own process (Gymnasium's ``AsyncVectorEnv``; tinyrl ids as ``tinyrl/<id>``).
    out : str or path, optional
        Directory to write ``model.npz`` into; None saves nothing.
    verbose : int
        1: a progress bar; 0: silent.
    eval_every, eval_episodes : int
        A greedy evaluation every ``eval_every`` steps (None: none) of ``eval_episodes``.
    final_episodes : int
    env_kwargs : dict, optional
        Passed to every copy's ``make`` and to the evaluation env's; default the preset's
        (RaceTrack-v0: training on the seen tracks, the final evaluation on the unseen).
    config : PPOConfig, optional
        Instead of the preset; ``hyperparameters`` override its fields.
    keep_best : bool
        For an env in :data:`SELECTION`: keep the checkpoint with the best validation score
        (True) or the last network (False). Other envs always keep the last one.

    Returns
    -------
    PPORun
    """
    keep_best = check_bool("keep_best", keep_best)  # before any env (async: processes) exists
    preset, default_envs, default_steps, train_kwargs, eval_kwargs = PRESETS.get(
        env_id.removeprefix("tinyrl/"), (PPOConfig, 4, 100_000, {}, {})
    )
    if env_kwargs is not None:  # the caller's choice replaces the preset's
        train_kwargs = eval_kwargs = env_kwargs
    steps = default_steps if steps is None else steps
    num_envs = default_envs if num_envs is None else num_envs
    tinyrl_env = is_tinyrl_id(env_id)
    backend = backend or ("tinyrl" if tinyrl_env else "sync")
    vector_id = env_id
    if backend == "tinyrl":
        vector_id = env_id.removeprefix("tinyrl/")
    elif tinyrl_env and not env_id.startswith("tinyrl/"):
        vector_id = "tinyrl/" + env_id
    envs = _native_vector_env(vector_id, num_envs, train_kwargs) if backend == "tinyrl" else None
    if envs is None:
        envs = make_vector_env(vector_id, num_envs, backend=backend, **train_kwargs)
    eval_env = make_env(env_id, **eval_kwargs)
    config = config or preset()
    hyperparameters.setdefault("total_steps", steps)  # the linear decay of lr ends here
    agent = PPO(
        envs.single_observation_space,
        envs.single_action_space,
        config=config,
        seed=seed,
        **hyperparameters,
    )
    keep = None
    every_start_episodes = SELECTION.get(env_id.removeprefix("tinyrl/"))
    if keep_best and every_start_episodes:
        every, start_at, episodes = every_start_episodes

        def validation_score(agent) -> float:  # starts seed + 3000..: neither training nor test
            return evaluate(eval_env, agent, n_episodes=episodes, seed=seed + 3000).mean

        keep = KeepBest(validation_score, every, start=start_at, networks=("theta", "obs_rms"))
    start = time.perf_counter()
    try:
        history = train_vector(
            envs,
            agent,
            total_steps=steps,
            seed=seed,
            verbose=verbose,
            eval_env=eval_env if eval_every else None,
            eval_every=eval_every,
            eval_episodes=eval_episodes,
            callbacks=() if keep is None else (keep,),
        )
    finally:
        envs.close()
    train_time = time.perf_counter() - start
    if keep is not None:
        keep.restore(agent)
    evaluation = evaluate(eval_env, agent, n_episodes=final_episodes, seed=seed + 1000)
    eval_time = time.perf_counter() - start - train_time
    model_path = None
    if out is not None:
        model_path = pathlib.Path(out) / "model.npz"
        model_path.parent.mkdir(parents=True, exist_ok=True)
        agent.save(model_path)
    return PPORun(agent, history, evaluation, train_time, model_path, eval_time, keep)
