"""The jobs of ``tinyrl train bc|gail|curriculum RaceTrack-v0``: record, train, race, save.

- ``bc``: record the scripted expert (:func:`record_demonstrations`, 7 laps of random1, with
  noise injection 0.2: a clone of the plain recording stalled or crashed on the track it
  was shown in 3 of 5 seeds, one of the noisy recording drove every track), fit
  :class:`BehaviouralCloning`;
- ``gail``: record the expert as the thesis did (7 laps of random1, no noise), train
  :class:`GAIL` (the thesis's GAIL reward signal, :meth:`GAILConfig.thesis`) on PPO;
- ``curriculum``: PPO through the thesis's three lessons (:class:`Curriculum`: progress
  thresholds 0.33 and 0.66, 100 episodes at least per lesson, smoothing), the cars of a
  track seeing and hitting each other in the last lesson.

GAIL and the curriculum train as ``tinyrl train ppo RaceTrack-v0`` does (its preset,
:data:`tinyrl.agents.run_ppo.PRESETS`: 16 cars on the seen tracks, 150k steps, PPOConfig's
defaults; not the thesis's PPO configuration, which had not learned to drive after 300k
steps). Every job then races the driver 3 laps of a seen track (random1) and of an unseen
one (track3) with :func:`race_metrics` and writes ``DIR/result.json``, ``DIR/model.npz``
(``PPO.load`` reads gail's and curriculum's, ``BehaviouralCloning.load`` bc's) and
``DIR/demonstrations.npz`` where it recorded them.
"""

from __future__ import annotations

import json
import pathlib
import sys
import time
from dataclasses import dataclass

from tinyrl._checks import check_choice, check_int, fail
from tinyrl.agents.behavioural_cloning import BehaviouralCloning
from tinyrl.agents.curriculum import Curriculum
from tinyrl.agents.demonstrations import record_demonstrations
from tinyrl.agents.gail_agent import GAIL
from tinyrl.agents.ppo import PPO
from tinyrl.agents.race_metrics import race_table
from tinyrl.agents.run_ppo import PRESETS
from tinyrl.agents.vector_training import train_vector
from tinyrl.envs import VectorRaceTrack

__all__ = [
    "ALGORITHMS",
    "ImitationRun",
    "train_imitation",
    "train_driver",
    "check_env_id",
    "run_command",
]

ALGORITHMS = ("bc", "gail", "curriculum")
ENV_ID = "RaceTrack-v0"
BC_NOISE = 0.2  # noise injection of the bc job's recording (why: the module docstring)
RACE_TRACKS = ("random1", "track3")  # one seen, one unseen


def check_env_id(env_id: str) -> str:
    """``env_id`` if it is RaceTrack-v0 (the jobs record and race its scripted expert)."""
    if env_id.removeprefix("tinyrl/") != ENV_ID:
        fail(
            "env_id",
            f"{ENV_ID} (bc, gail and curriculum learn from its scripted driver and its lessons)",
            env_id,
        )
    return env_id


@dataclass
class ImitationRun:
    """What :func:`train_imitation` returns: the driver, the race rows (one per track of
    ``RACE_TRACKS``), the ``train_vector`` History (None for bc), seconds of training, the
    output folder (or None), and the job's own extras (the curriculum's switches, ...)."""

    algorithm: str
    driver: object
    races: list
    history: object
    train_time: float
    out: pathlib.Path | None
    extras: dict

    def summary(self) -> str:
        """The lines the command prints."""
        lines = [f"{ENV_ID}: {self.algorithm} trained in {self.train_time:.0f} s"]
        for row in self.races:
            lines.append(
                f"  {row['track']}: {row['laps']} laps, lap time {row['lap_time']:.1f} s, "
                f"crashes per lap {row['crashes_per_lap']:.2f}, full throttle "
                f"{row['full_throttle']:.0%}"
            )
        return "\n".join(lines)


def train_imitation(
    algorithm,
    env_id=ENV_ID,
    *,
    steps=None,
    seed=0,
    num_envs=None,
    out=None,
    verbose=1,
    race_laps=3,
    max_lap_steps=1500,
) -> ImitationRun:
    """Run the ``algorithm`` job (see the module docstring) and return an :class:`ImitationRun`.

    ``steps`` and ``num_envs`` are the PPO preset's by default (gail, curriculum); bc has
    no environment steps (it learns from the recording), so ``steps`` must be None.
    ``race_laps`` laps are raced on each track, a lap not done in ``max_lap_steps`` ending
    the race.
    """
    check_choice("algorithm", algorithm, ALGORITHMS)
    check_env_id(env_id)
    seed = check_int("seed", seed, low=0)
    out = None if out is None else pathlib.Path(out)
    start = time.perf_counter()
    driver, history, demos, extras = train_driver(
        algorithm, steps=steps, seed=seed, num_envs=num_envs, verbose=verbose
    )
    train_time = time.perf_counter() - start
    races = race_table(
        driver, list(RACE_TRACKS), laps=race_laps, seed=seed, max_lap_steps=max_lap_steps
    )
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        if demos is not None:
            demos.save(out / "demonstrations.npz")
        getattr(driver, "ppo", driver).save(out / "model.npz")  # PPO's, or the clone's
        result = {
            "algorithm": algorithm,
            "env_id": env_id,
            "seed": seed,
            "train_time": train_time,
            "races": races,
            **extras,
        }
        (out / "result.json").write_text(json.dumps(result, indent=1, default=float))
    return ImitationRun(algorithm, driver, races, history, train_time, out, extras)


def train_driver(algorithm, *, steps=None, seed=0, num_envs=None, verbose=0, demo_laps=7):
    """Record and train one driver of ``algorithm`` (one of :data:`ALGORITHMS`, or "ppo":
    PPO alone on the same preset): ``(driver, History or None, Demonstrations or None,
    extras)``; bc and gail record ``demo_laps`` laps (the thesis's 7). :func:`train_imitation`
    and the comparison study (:mod:`tinyrl.agents.race_study`) train their cars through it."""
    check_choice("algorithm", algorithm, ALGORITHMS + ("ppo",))
    seed = check_int("seed", seed, low=0)
    preset, default_envs, default_steps, train_kwargs, _ = PRESETS[ENV_ID]
    extras, history, demos = {}, None, None
    if algorithm == "bc":
        if steps is not None:
            fail("steps", "None for bc (it learns from the recording, not from env steps)", steps)
        demos = record_demonstrations(noise=BC_NOISE, seed=seed, laps=demo_laps)
        env = VectorRaceTrack(1)
        driver = BehaviouralCloning(
            env.single_observation_space, env.single_action_space, seed=seed
        )
        fit = driver.fit(demos, verbose=verbose)
        extras.update(pairs=len(demos), best_epoch=fit.best_epoch, val_loss=min(fit.val_loss))
        return driver, history, demos, extras
    steps = check_int("steps", default_steps if steps is None else steps, low=1)
    num_envs = check_int("num_envs", default_envs if num_envs is None else num_envs, low=1)
    envs = VectorRaceTrack(num_envs, **train_kwargs)
    spaces = envs.single_observation_space, envs.single_action_space
    config = preset(total_steps=steps)
    callbacks = ()
    if algorithm == "gail":
        demos = record_demonstrations(seed=seed, laps=demo_laps)
        driver = GAIL(*spaces, demos, config=config, seed=seed)
    else:
        driver = PPO(*spaces, config=config, seed=seed)
        if algorithm == "curriculum":
            curriculum = Curriculum(total_steps=steps)
            curriculum.apply(envs)
            callbacks = (curriculum,)
    history = train_vector(
        envs, driver, total_steps=steps, seed=seed, callbacks=callbacks, verbose=verbose
    )
    if algorithm == "curriculum":
        extras["switches"] = [list(s) for s in curriculum.switches]
    extras["steps"] = history.total_steps
    return driver, history, demos, extras


def run_command(algorithm, env_id, *, steps, seed, out, quiet) -> int:
    """``tinyrl train bc|gail|curriculum RaceTrack-v0``: the job, its summary; exit code."""
    try:
        run = train_imitation(
            algorithm, env_id, steps=steps, seed=seed, out=out, verbose=0 if quiet else 1
        )
    except (TypeError, ValueError) as error:  # a user error: one line, exit 2
        print(f"tinyrl train {algorithm}: {error}", file=sys.stderr)
        return 2
    print(run.summary())
    print(f"saved {run.out / 'result.json'}")
    return 0
