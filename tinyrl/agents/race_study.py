"""The racing thesis's comparison (chapter 4): RL, IL and CL cars against the scripted driver.

Each kind trains one car per seed (default 5, the fresh :data:`SEEDS`) on the seen tracks
(:func:`tinyrl.agents.run_imitation.train_driver`, run_ppo's RaceTrack preset: 16 copies,
``steps`` environment steps):

- **RL**: PPO alone (the thesis's CARL);
- **IL**: GAIL from 7 recorded laps of random1 beside the extrinsic reward (CAIL: strength
  0.2, extrinsic 1.0);
- **CL**: PPO through the three lessons (CACHCUL: :class:`~tinyrl.agents.curriculum.Curriculum`);
- **scripted**: :class:`~tinyrl.envs.race_driver.CentreLineDriver`, standing in for the
  thesis's human players (one driver: it is deterministic, so it has no SD).

Every driver then races ``laps`` laps (the thesis's 7) of each track of each scenario with
:func:`~tinyrl.agents.race_metrics.race_metrics`, and the table averages as the thesis does:
per car over its finished laps, then over the scenarios, then over the cars of a kind, for
seen and unseen tracks apart. SD (ddof 1) and CV = SD / mean are over the cars of a kind.

**Scenarios, mapped.** The thesis shows its three scenarios only as pictures (its Figures
31-33) and reports each of its hand-made tracks 1-3 twice: "seen" by cars that had trained
on it, "unseen" by cars trained on others. Here every car trains once, on ``tracks.SEEN``, so
a scenario is a pair (a seen track, an unseen track), :data:`SCENARIOS`: the hand-made
track1 / track3, track2 / random8, and random1 (the demonstrations' track) / random9. The
thesis races several agents at once; here each car races alone (no car collisions in the
race), and a lap not finished in ``max_lap_steps`` (default 100 s; the scripted driver's
slowest, track3, takes 39.5 s) ends that car's race. The ``finished`` column is the share
of the laps offered that a kind finished: the lap-time, throttle and crash means are over
finished laps only (as race_metrics summarises), so read them beside it.

>>> records = race_records("scripted", 0, CentreLineDriver(), SCENARIOS[:1], laps=1)
>>> [(r["track"], r["group"], round(r["lap_time"], 1), r["crashes"]) for r in records]
[('track1', 'seen', 19.8, 0), ('track3', 'unseen', 39.5, 0)]
"""

from __future__ import annotations

import csv
import multiprocessing
import os
import time

import numpy as np

from tinyrl._checks import check_int, fail
from tinyrl.agents.race_metrics import BINS, race_metrics
from tinyrl.agents.run_imitation import train_driver
from tinyrl.envs.race_driver import CentreLineDriver

__all__ = [
    "KINDS",
    "SCENARIOS",
    "SEEDS",
    "STEPS",
    "COLUMNS",
    "LAP_FIELDS",
    "race_records",
    "study_table",
    "run_study",
    "write_csv",
    "read_csv",
]

KINDS = {"RL": "ppo", "IL": "gail", "CL": "curriculum"}  # kind -> train_driver's algorithm
SCENARIOS = (("track1", "track3"), ("track2", "random8"), ("random1", "random9"))
SEEDS = (100, 101, 102, 103, 104)  # fresh: seeds 0-6 were used while building (note-17)
STEPS = 150_000  # run_ppo's RaceTrack budget; 15 cars: 1,270 s of CPU (note-17a)
METRICS = ("lap_time", "full_throttle", "medium_throttle", "low_throttle", "crashes_per_lap")
COLUMNS = ("kind", "tracks", "cars", "finished") + tuple(
    f"{m}{suffix}" for m in METRICS for suffix in ("", "_sd", "_cv")
)
LAP_FIELDS = ("kind", "car", "scenario", "group", "track", "lap", "finished", "lap_time")
LAP_FIELDS += BINS + ("crashes",)


def race_records(kind, car, driver, scenarios, *, laps=7, max_lap_steps=1000) -> list:
    """One dict per lap raced (:data:`LAP_FIELDS`) by ``driver`` on every track of
    ``scenarios``; the laps after the first unfinished one are not raced, so not listed."""
    records = []
    for scenario, pair in enumerate(scenarios):
        for group, track in zip(("seen", "unseen"), pair):
            m = race_metrics(driver, track, laps=laps, seed=car, max_lap_steps=max_lap_steps)
            for lap in range(min(m.completed + 1, laps)):
                row = dict(kind=kind, car=car, scenario=scenario, group=group, track=track)
                row.update(lap=lap + 1, finished=int(lap < m.completed))
                row["lap_time"] = float(m.lap_times[lap])
                row.update({b: float(m.shares[lap, k]) for k, b in enumerate(BINS)})
                row["crashes"] = int(m.crashes[lap])
                records.append(row)
    return records


def _mean_sd_cv(values):
    """Mean, SD (ddof 1) and CV of the finite ``values`` (NaN where too few)."""
    v = np.asarray([x for x in values if np.isfinite(x)])
    mean = float(v.mean()) if len(v) else np.nan
    sd = float(v.std(ddof=1)) if len(v) > 1 else np.nan
    return mean, sd, sd / mean if mean else np.nan


def _car_means(mine, field, cars, tracks):
    """Per car: the mean over ``tracks`` of its mean ``field`` over the finished laps of a
    track (tracks without a finished lap left out; NaN if none)."""
    values = []
    for car in cars:
        per_track = []
        for track in tracks:
            key = (car, track)
            done = [r[field] for r in mine if (r["car"], r["track"]) == key and r["finished"]]
            if done:
                per_track.append(np.mean(done))
        values.append(float(np.mean(per_track)) if per_track else np.nan)
    return values


def study_table(records, *, laps=7) -> list:
    """The table: one row (:data:`COLUMNS`) per kind and group of tracks (seen, unseen).

    Per car and track: the mean over its finished laps; per car: the mean of those over the
    scenarios (the tracks it finished a lap of); per kind: mean, SD and CV over its cars.
    ``finished`` is the share of the ``laps`` x scenarios x cars laps offered that were done.
    """
    laps = check_int("laps", laps, low=1)
    fields = {"lap_time": "lap_time", "crashes_per_lap": "crashes"}
    fields.update({f"{b}_throttle": b for b in BINS[:3]})
    rows = []
    for kind in dict.fromkeys(r["kind"] for r in records):
        for group in ("seen", "unseen"):
            mine = [r for r in records if (r["kind"], r["group"]) == (kind, group)]
            if not mine:
                continue
            cars = sorted({r["car"] for r in mine})
            tracks = sorted({r["track"] for r in mine})
            done = sum(r["finished"] for r in mine)
            row = dict(kind=kind, tracks=group, cars=len(cars))
            row["finished"] = done / (laps * len(tracks) * len(cars))
            for metric, field in fields.items():
                mean, sd, cv = _mean_sd_cv(_car_means(mine, field, cars, tracks))
                row.update({metric: mean, f"{metric}_sd": sd, f"{metric}_cv": cv})
            rows.append(row)
    return rows


def _race_car(task):
    """Train one car and race it: (its lap records, its training summary). In a worker."""
    kind, car, steps, scenarios, laps, max_lap_steps, demo_laps, sample = task
    start = time.process_time()
    driver, history, _, extras = train_driver(
        KINDS[kind], steps=steps, seed=car, verbose=0, demo_laps=demo_laps
    )
    train_cpu = time.process_time() - start
    if sample:  # a draw from pi(.|s) each step (GAIL's policy is its PPO's), seeded by car
        policy = getattr(driver, "ppo", driver)
        driver = lambda obs: policy.act(obs, explore=True)  # noqa: E731
    records = race_records(kind, car, driver, scenarios, laps=laps, max_lap_steps=max_lap_steps)
    returns = history.returns
    summary = dict(kind=kind, car=car, steps=history.total_steps, episodes=len(returns))
    summary["last100_return"] = float(returns[-100:].mean()) if len(returns) else np.nan
    for name in ("gail_expert_estimate", "gail_policy_estimate"):  # at the last 5 updates
        values = history.metrics.get(name, np.array([np.nan]))
        values = values[np.isfinite(values)][-5:]
        summary[name] = float(values.mean()) if len(values) else np.nan
    summary["switches"] = " ".join(f"{s}:{lesson}" for s, _, lesson in extras.get("switches", []))
    summary.update(train_cpu=train_cpu, race_cpu=time.process_time() - start - train_cpu)
    return records, summary


def run_study(
    *,
    seeds=SEEDS,
    steps=STEPS,
    scenarios=SCENARIOS,
    laps=7,
    kinds=tuple(KINDS),
    workers=2,
    max_lap_steps=1000,
    demo_laps=7,
    sample=False,
    progress=None,
):
    """Train and race every car; ``(lap records, one training summary per car)``.

    Each car is one task, trained from its own seed, so the records do not depend on
    ``workers`` (processes; 1: in this process). The IL cars learn from ``demo_laps`` laps
    of the scripted driver on random1 (the thesis's 7). The learned cars race their greedy
    action (the policy's mean, as race_metrics and notebook 09), or with ``sample`` a draw
    from the policy each step. A car's summary: steps, episodes, mean
    return of its last 100 training episodes, GAIL's discriminator estimates, the
    curriculum's switches ("step:lesson"), CPU seconds of training and racing.
    ``progress(done, total, summary)`` is called after each car. The scripted driver races
    in this process.
    """
    seeds = [check_int("seeds", s, low=0) for s in seeds]
    if not seeds or len(set(seeds)) != len(seeds):
        fail("seeds", "one or more different seeds", seeds)
    steps = check_int("steps", steps, low=1)
    laps = check_int("laps", laps, low=1)
    workers = check_int("workers", workers, low=1)
    for kind in kinds:
        if kind not in KINDS:
            fail("kinds", f"a list of {', '.join(KINDS)}", kinds)
    demo_laps = check_int("demo_laps", demo_laps, low=1)
    tasks = [
        (k, s, steps, tuple(scenarios), laps, max_lap_steps, demo_laps, bool(sample))
        for k in kinds
        for s in seeds
    ]
    records = race_records(
        "scripted", 0, CentreLineDriver(), scenarios, laps=laps, max_lap_steps=max_lap_steps
    )
    cars = []
    if workers == 1:
        results = map(_race_car, tasks)
    else:  # children inherit the single-threaded BLAS settings of the environment
        pool = multiprocessing.get_context("fork").Pool(min(workers, len(tasks)))
        results = pool.imap(_race_car, tasks)
    try:
        for done, (rows, summary) in enumerate(results, start=1):
            records += rows
            cars.append(summary)
            if progress is not None:
                progress(done, len(tasks), summary)
    finally:
        if workers > 1:
            pool.terminate()
    return records, cars


def write_csv(rows, path, fields=None) -> str:
    """Write dict ``rows`` to ``path`` (columns ``fields``, default the first row's keys)."""
    fields = list(fields or rows[0])
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=fields)
        writer.writeheader()
        writer.writerows(rows)
    return os.fspath(path)


def read_csv(path) -> list:
    """The rows :func:`write_csv` wrote: numbers as int or float again (NaN included)."""

    def value(text):
        for kind in (int, float):
            try:
                return kind(text)
            except ValueError:
                pass
        return text

    with open(path, newline="") as f:
        return [{k: value(v) for k, v in row.items()} for row in csv.DictReader(f)]
