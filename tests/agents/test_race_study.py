"""The racing comparison: its table's averaging, SD and CV, its CSVs, its inputs, its command."""

import math

import numpy as np
import pytest

from tinyrl.agents.race_study import (
    COLUMNS,
    LAP_FIELDS,
    SCENARIOS,
    read_csv,
    run_study,
    study_table,
    write_csv,
)
from tinyrl.agents.run_race import format_table, parse_seeds
from tinyrl.cli import main


def lap(car, track, number, finished, lap_time, full, medium=0.0, crashes=0, kind="A"):
    group = "unseen" if track.startswith("u") else "seen"
    row = dict(kind=kind, car=car, scenario=int(track[-1]), group=group, track=track)
    row.update(lap=number, finished=finished, lap_time=lap_time, full=full, medium=medium)
    row.update(low=0.0, other=1.0 - full - medium, crashes=crashes)
    return row


# kind A, seen tracks s1 and s2 (two scenarios), two cars, two laps each
RECORDS = [
    lap(1, "s1", 1, 1, 10.0, 1.0),
    lap(1, "s1", 2, 1, 12.0, 0.5, medium=0.5, crashes=2),  # car 1 on s1: 11 s, 0.75, 1 crash
    lap(1, "s2", 1, 1, 20.0, 1.0),
    lap(1, "s2", 2, 0, math.nan, 0.2, crashes=5),  # not finished: left out of the means
    lap(2, "s1", 1, 0, math.nan, 0.9, crashes=9),  # car 2 never finishes s1
    lap(2, "s2", 1, 1, 14.0, 1.0, crashes=1),
    lap(2, "s2", 2, 1, 16.0, 1.0, crashes=3),  # car 2 on s2: 15 s, 2 crashes
    lap(1, "u1", 1, 0, math.nan, 0.0, kind="B"),
]


def test_the_table_averages_laps_then_scenarios_then_cars_with_sd_and_cv_over_cars():
    rows = study_table(RECORDS, laps=2)
    assert [(r["kind"], r["tracks"]) for r in rows] == [("A", "seen"), ("B", "unseen")]
    a = rows[0]
    assert set(a) == set(COLUMNS)
    # per car: car 1 = mean(11, 20) = 15.5 s, car 2 = 15 s (it finished only s2)
    assert a["cars"] == 2 and a["finished"] == 5 / 8
    assert a["lap_time"] == pytest.approx(15.25)
    assert a["lap_time_sd"] == pytest.approx(np.std([15.5, 15.0], ddof=1))
    assert a["lap_time_cv"] == pytest.approx(np.std([15.5, 15.0], ddof=1) / 15.25)
    assert a["full_throttle"] == pytest.approx((0.875 + 1.0) / 2)
    assert a["medium_throttle"] == pytest.approx((0.125 + 0.0) / 2)
    assert a["crashes_per_lap"] == pytest.approx(1.25)  # cars 0.5 and 2
    assert a["crashes_per_lap_sd"] == pytest.approx(np.std([0.5, 2.0], ddof=1))
    assert a["crashes_per_lap_cv"] == pytest.approx(np.std([0.5, 2.0], ddof=1) / 1.25)
    b = rows[1]  # one car, no finished lap: no means, no SD, nothing finished
    assert b["finished"] == 0 and math.isnan(b["lap_time"]) and math.isnan(b["lap_time_sd"])
    assert "-" in format_table(rows).splitlines()[-1]


def test_the_csvs_round_trip_numbers_and_nan(tmp_path):
    table = study_table(RECORDS, laps=2)
    back = read_csv(write_csv(table, tmp_path / "table.csv", COLUMNS))
    assert list(back[0]) == list(COLUMNS)
    for row, again in zip(table, back):
        for key, value in row.items():
            if isinstance(value, float) and math.isnan(value):
                assert math.isnan(again[key])
            else:
                assert again[key] == value, key
    laps = read_csv(write_csv(RECORDS, tmp_path / "laps.csv", LAP_FIELDS))
    assert study_table(laps, laps=2)[0] == pytest.approx(table[0], nan_ok=True)


@pytest.mark.parametrize(
    "kwargs, name",
    [
        (dict(seeds=[3, 3]), "seeds"),
        (dict(seeds=[]), "seeds"),
        (dict(seeds=[-1]), "seeds"),
        (dict(steps=0), "steps"),
        (dict(laps=0), "laps"),
        (dict(workers=0), "workers"),
        (dict(kinds=["RL", "BC"]), "kinds"),
    ],
)
def test_bad_study_input_is_refused_naming_the_argument(kwargs, name):
    with pytest.raises(ValueError, match=f"^{name}: expected"):
        run_study(**{"scenarios": SCENARIOS[:1], **kwargs})


@pytest.mark.parametrize("text", ["x", "3,3", "-1", "5-2", "", "1,,2"])
def test_bad_seed_lists_are_refused(text):
    with pytest.raises(ValueError, match="^--seeds: expected"):
        parse_seeds(text)


def test_seed_lists_and_ranges():
    assert parse_seeds("100-102") == (100, 101, 102) and parse_seeds("7,3") == (7, 3)


def test_tinyrl_race_on_a_tiny_budget_writes_its_table_and_figures(tmp_path, capsys):
    out = tmp_path / "race"
    argv = ["race", "--fast", "--steps", "512", "--laps", "1", "--workers", "1", "--quiet"]
    assert main(argv + ["--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "scripted seen" in " ".join(printed.split())
    table = read_csv(out / "table.csv")
    assert [(r["kind"], r["tracks"]) for r in table][::2] == [
        ("scripted", "seen"), ("RL", "seen"), ("IL", "seen"), ("CL", "seen")
    ]  # fmt: skip
    assert table[0]["finished"] == 1.0 and table[0]["lap_time"] == pytest.approx(19.8)
    for name in ("lap_times", "crashes", "throttle"):
        assert (out / f"{name}.png").stat().st_size > 0
    again = tmp_path / "again"  # --load remakes the table from laps.csv, without training
    assert main(["race", "--load", str(out), "--out", str(again), "--quiet"]) == 0
    for row, back in zip(table, read_csv(again / "table.csv")):
        assert back == pytest.approx(row, nan_ok=True)


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--seeds", "1,1"], "--seeds: expected different integers"),
        (["--load", "no-such-folder"], "--load: expected a folder with the laps.csv"),
        (["--steps", "0"], "--steps: must be a positive integer"),
    ],
)
def test_bad_race_arguments_are_one_line_and_exit_code_2(argv, message, tmp_path, capsys):
    try:
        code = main(["race", "--fast", "--out", str(tmp_path / "r"), *argv])
    except SystemExit as error:  # argparse's own errors
        code = error.code
    err = capsys.readouterr().err
    assert code == 2 and message in err and "Traceback" not in err


def test_race_out_that_is_a_file_is_refused(tmp_path, capsys):
    target = tmp_path / "a-file"
    target.write_text("x")
    assert main(["race", "--fast", "--out", str(target)]) == 2
    assert "--out: expected a folder, got the file" in capsys.readouterr().err


def test_module_doctest():
    import doctest

    import tinyrl.agents.race_study as module

    result = doctest.testmod(module)
    assert result.attempted > 0 and result.failed == 0


def test_load_refuses_a_csv_that_is_not_a_laps_csv(tmp_path, capsys):
    (tmp_path / "laps.csv").write_text("kind,car\nRL,1\n")
    assert main(["race", "--load", str(tmp_path), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "--load: expected a laps.csv with the columns kind, car, scenario" in err
    assert "Traceback" not in err


def test_sample_races_draws_of_the_policy_not_its_mean():
    kwargs = dict(kinds=["RL"], seeds=[1], steps=64, scenarios=SCENARIOS[:1], laps=1)
    kwargs.update(workers=1, max_lap_steps=40, demo_laps=1)
    greedy, _ = run_study(**kwargs)
    sampled, _ = run_study(**kwargs, sample=True)
    mine = [(g, s) for g, s in zip(greedy, sampled) if g["kind"] == "RL"]
    assert len(mine) == 2  # one unfinished lap on each track
    # an untrained mean is a throttle near 0 in every step; a draw of N(mu, 1) is not
    assert all(g["other"] == 1.0 for g, _ in mine)
    assert all(s["other"] < 0.8 for _, s in mine)
