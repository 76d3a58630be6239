"""Every solution grades 100 %, every generated exercise 0 with each function reported as
not implemented, and every mutant loses points on exactly the checks its header names,
with its mistake named. Parametrised over every exercise and mutant found."""

import glob
import os
import pathlib
import re
from concurrent.futures import ThreadPoolExecutor

import pytest

from tinyrl.grading.exercises import discover, get
from tinyrl.grading.spec import MUTATES_INPUT

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MUTANTS = os.path.join(ROOT, "tests", "grading", "mutants")
EXERCISES = discover()

HEADER = re.compile(r"^# expect: fails=(\S+) mistake=(\S+)", re.MULTILINE)
MUTANT_FILES = sorted(glob.glob(os.path.join(MUTANTS, "[0-9][0-9]_*.py")))


pytestmark = pytest.mark.xdist_group("graded-reports")  # one worker grades them, once


def _mutant_cases():
    return [pytest.param(p, id=os.path.basename(p)[:-3]) for p in MUTANT_FILES]


@pytest.fixture(scope="session")
def reports(tmp_path_factory):
    """Every solution, exercise stub and mutant, graded once, two at a time:
    ``{("solution" | "stub" | "mutant", key): Report}``."""
    from tinyrl.grading import source
    from tinyrl.grading.batch import grade_one

    folder = tmp_path_factory.mktemp("mutants")
    jobs = {}
    for exercise_id in EXERCISES:
        solution = glob.glob(os.path.join(ROOT, "solutions", f"{exercise_id}_*.ipynb"))[0]
        jobs[("solution", exercise_id)] = solution
        jobs[("stub", exercise_id)] = os.path.join(ROOT, "exercises", os.path.basename(solution))
    for path in MUTANT_FILES:
        exercise_id = os.path.basename(path)[:2]
        if exercise_id not in EXERCISES:
            continue
        solution = jobs[("solution", exercise_id)]
        target = folder / os.path.basename(path)
        target.write_text(
            f"# tinyrl-exercise: {exercise_id}\n"
            + source.load(solution).source
            + "\n"
            + pathlib.Path(path).read_text()
        )
        jobs[("mutant", os.path.basename(path))] = str(target)
    with ThreadPoolExecutor(max_workers=2) as pool:
        graded = dict(zip(jobs, pool.map(grade_one, jobs.values())))
    return graded


@pytest.mark.parametrize("exercise_id", sorted(EXERCISES))
def test_solution_grades_full_marks(exercise_id, reports):
    report = reports["solution", exercise_id]
    assert report.exercise == exercise_id
    assert report.score == report.max_score > 0, report.table()
    assert all(c.status == "pass" for c in report.checks)


@pytest.mark.parametrize("exercise_id", sorted(EXERCISES))
def test_exercise_stub_grades_zero_cleanly(exercise_id, reports):
    report = reports["stub", exercise_id]
    assert report.score == 0 and report.import_error is None, report.table()
    for check in report.checks:
        assert check.status == "unimplemented", (check.name, check.feedback)
        assert f"{check.function} is not implemented yet" in check.feedback


@pytest.mark.parametrize("exercise_id", sorted(EXERCISES))
def test_notebook_metadata_matches_the_exercise(exercise_id, solution_path):
    from tinyrl.grading.source import read_notebook

    meta = read_notebook(solution_path(exercise_id))["metadata"]["tinyrl"]
    assert meta["exercise"] == exercise_id
    assert float(meta["points"]) == get(exercise_id).max_score


@pytest.mark.parametrize("path", _mutant_cases())
def test_mutant_loses_exactly_its_checks_and_is_named(path, reports):
    code = pathlib.Path(path).read_text()
    header = HEADER.search(code)
    assert header, f"{path} needs a '# expect: fails=<checks> mistake=<id>' line"
    exercise_id = os.path.basename(path)[:2]
    report = reports["mutant", os.path.basename(path)]
    lost = {c.name for c in report.checks if c.score < c.points}
    assert lost == set(header.group(1).split(",")), report.table()
    named = {c.name: c.mistake for c in report.checks if c.name in lost}
    assert header.group(2) in named.values(), report.table()
    if header.group(2) == MUTATES_INPUT:  # the grader's own diagnosis, for every function
        assert any("changed its argument" in c.feedback for c in report.checks)
        return
    mistake = next(
        m for c in get(exercise_id).checks for m in c.mistakes if m.id == header.group(2)
    )
    assert any(mistake.message in c.feedback for c in report.checks)


@pytest.mark.parametrize("exercise_id", sorted(EXERCISES))
def test_every_known_mistake_has_a_mutant(exercise_id):
    declared = {m.id for c in get(exercise_id).checks for m in c.mistakes}
    covered = {
        HEADER.search(pathlib.Path(p).read_text()).group(2)
        for p in MUTANT_FILES
        if os.path.basename(p).startswith(exercise_id)
    }
    assert declared <= covered, (
        f"mistakes without a mutant in tests/grading/mutants: {sorted(declared - covered)}"
    )
