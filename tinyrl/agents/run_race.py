"""The job of ``tinyrl race``: the RL / IL / CL comparison (:mod:`~tinyrl.agents.race_study`),
its table as CSV, its figures, and the table printed.

It writes ``DIR/laps.csv`` (one row per lap raced: the raw data), ``DIR/table.csv`` (one row
per kind and seen / unseen tracks, :data:`~tinyrl.agents.race_study.COLUMNS`),
``DIR/cars.csv`` (per car: its training's summary and CPU seconds) and the PNGs of
:mod:`tinyrl.plot.race`. ``--load DIR`` remakes the table and the figures from an earlier
run's ``laps.csv`` without training; ``--sample`` races the learned cars' sampled actions
instead of their means (the default, as ``race_metrics`` and notebook 09 race them).
FAST (``--fast`` or ``TINYRL_FAST=1``): one car per kind, 2,048 steps, one scenario, 2 laps
of at most 25 s, GAIL from 1 recorded lap: a check that everything runs, not a result.
"""

from __future__ import annotations

import math
import os
import pathlib
import sys
import time

from tinyrl._checks import check_int, fail
from tinyrl.agents.race_study import (
    COLUMNS,
    LAP_FIELDS,
    SCENARIOS,
    SEEDS,
    STEPS,
    read_csv,
    run_study,
    study_table,
    write_csv,
)

__all__ = ["FAST", "parse_seeds", "race", "format_table", "run_command"]

FAST = dict(seeds=(100,), steps=2048, scenarios=SCENARIOS[:1], laps=2, max_lap_steps=250)
FAST.update(demo_laps=1)
FULL = dict(seeds=SEEDS, steps=STEPS, scenarios=SCENARIOS, laps=7, max_lap_steps=1000)


def parse_seeds(text) -> tuple:
    """``"100,101"`` or ``"100-104"`` (both ends in) as a tuple of different seeds >= 0."""
    try:
        if "-" in text.strip()[1:]:
            low, high = (int(x) for x in text.split("-", 1))
            seeds = tuple(range(low, high + 1))
        else:
            seeds = tuple(int(x) for x in text.split(","))
    except ValueError:
        seeds = ()
    if not seeds or min(seeds) < 0 or len(set(seeds)) != len(seeds):
        fail("--seeds", "different integers >= 0 like 100,101 or 100-104", text)
    return seeds


def race(out, *, fast=None, seeds=None, steps=None, laps=None, workers=2, sample=False, verbose=1):
    """Run the study (FULL settings unless ``fast``, default ``$TINYRL_FAST``), write its
    files into ``out``; ``(table rows, lap records, car summaries, wall seconds)``."""
    if fast is None:
        fast = os.environ.get("TINYRL_FAST", "") not in ("", "0")
    settings = dict(FAST if fast else FULL)
    settings.update({k: v for k, v in dict(seeds=seeds, steps=steps, laps=laps).items() if v})
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)

    def progress(done, total, car):
        if verbose:
            print(
                f"  car {done}/{total}: {car['kind']} seed {car['car']}: last-100 return "
                f"{car['last100_return']:.2f}, {car['train_cpu'] + car['race_cpu']:.0f} s CPU",
                flush=True,
            )

    start = time.perf_counter()
    records, cars = run_study(
        sample=sample, **settings, workers=check_int("workers", workers, low=1), progress=progress
    )
    wall = time.perf_counter() - start
    table = study_table(records, laps=settings["laps"])
    write_csv(records, out / "laps.csv", LAP_FIELDS)
    write_csv(table, out / "table.csv", COLUMNS)
    write_csv(cars, out / "cars.csv")
    return table, records, cars, wall


def _cell(value, digits):
    """A number for the printed table: '-' for NaN."""
    return "-" if isinstance(value, float) and math.isnan(value) else f"{value:.{digits}f}"


def format_table(table) -> str:
    """The table as aligned text: mean (SD, CV) of each metric per kind and tracks."""
    lines = [
        f"{'kind':9}{'tracks':8}{'cars':>5}{'finished':>9}  {'lap time s (SD, CV)':22}"
        f"{'full throttle (SD)':20}{'medium':8}{'low':7}{'crashes/lap (SD, CV)':22}"
    ]
    for r in table:
        lines.append(
            f"{r['kind']:9}{r['tracks']:8}{r['cars']:>5}{r['finished']:>9.0%}  "
            + f"{_cell(r['lap_time'], 1)} ({_cell(r['lap_time_sd'], 1)}, "
            f"{_cell(r['lap_time_cv'], 2)})".ljust(22)
            + f"{_cell(r['full_throttle'], 2)} ({_cell(r['full_throttle_sd'], 2)})".ljust(20)
            + f"{_cell(r['medium_throttle'], 2):8}{_cell(r['low_throttle'], 2):7}"
            + f"{_cell(r['crashes_per_lap'], 2)} ({_cell(r['crashes_per_lap_sd'], 2)}, "
            f"{_cell(r['crashes_per_lap_cv'], 2)})"
        )
    return "\n".join(lines)


def run_command(*, out, fast, seeds, steps, laps, workers, load, quiet, sample=False) -> int:
    """``tinyrl race``: the study (or ``load``'s laps.csv), its files, the table; exit code."""
    from tinyrl.plot.race import save_study_figures

    try:
        seeds = None if seeds is None else parse_seeds(seeds)
        if os.path.exists(out) and not os.path.isdir(out):
            raise ValueError(f"--out: expected a folder, got the file {out}")
        if load is not None:
            path = pathlib.Path(load) / "laps.csv"
            if not path.is_file():
                fail("--load", "a folder with the laps.csv of an earlier tinyrl race", load)
            records = read_csv(path)
            if not records or set(LAP_FIELDS) - set(records[0]):
                fail("--load", f"a laps.csv with the columns {', '.join(LAP_FIELDS)}", str(path))
            table = study_table(records, laps=laps or max(r["lap"] for r in records))
            pathlib.Path(out).mkdir(parents=True, exist_ok=True)
            write_csv(table, pathlib.Path(out) / "table.csv", COLUMNS)
        else:
            table, records, cars, wall = race(
                out,
                fast=fast or None,
                seeds=seeds,
                steps=steps,
                laps=laps,
                workers=workers,
                sample=sample,
                verbose=not quiet,
            )
            if not quiet:
                cpu = sum(c["train_cpu"] + c["race_cpu"] for c in cars)
                print(f"{len(cars)} cars in {wall:.0f} s wall, {cpu:.0f} s CPU in the workers")
    except (TypeError, ValueError, OSError) as error:  # a user error: one line, exit 2
        print(f"tinyrl race: error: {error}", file=sys.stderr)
        return 2
    figures = save_study_figures(table, records, out)
    print(format_table(table))
    print(f"saved {os.path.join(out, 'table.csv')} and {len(figures)} figures in {out}")
    return 0
