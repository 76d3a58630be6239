"""A notebook's check cells against the grader's mutants: a student whose function the
grader catches must already see a failing check cell (red), not green and then points lost.

For every mutant ``tests/grading/mutants/NN_*.py`` of exercises 01-06 and 10, the functions of
the checks its header says it fails (``# expect: fails=<checks>``) are looked up in the
exercise; each of their check cells (``def check_<function>()`` in the solution notebook)
runs after the solution's code with the mutant appended, exactly as the student's kernel
would run them, and must raise. On the solution itself every check cell must pass.
"""

import ast
import contextlib
import glob
import io
import os
import pathlib
import re
import signal

import pytest

from tinyrl.grading import source
from tinyrl.grading.exercises import get

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MUTANTS = os.path.join(ROOT, "tests", "grading", "mutants")
HEADER = re.compile(r"^# expect: fails=(\S+) mistake=(\S+)", re.MULTILINE)
EXERCISE_IDS = ("01", "02", "03", "04", "05", "06", "10")
SECONDS = 20  # a check cell that runs longer on a mutant is no quick red light either


def _solution(exercise_id):
    (path,) = glob.glob(os.path.join(ROOT, "solutions", f"{exercise_id}_*.ipynb"))
    return path


def check_cells(exercise_id) -> dict:
    """``{function: [source of each check cell named check_<function>]}`` of a solution."""
    cells = {}
    for cell in source.read_notebook(_solution(exercise_id))["cells"]:
        if cell.get("cell_type") != "code" or "check" not in cell["metadata"].get("tags", []):
            continue
        text = source.cell_source(cell)
        for node in ast.parse(text).body:
            if isinstance(node, ast.FunctionDef) and node.name.startswith("check_"):
                cells.setdefault(node.name[len("check_") :], []).append(text)
    return cells


class CellTimeout(BaseException):
    """The check cell ran past ``SECONDS`` (a BaseException: the cell cannot catch it)."""


def _alarm(signum, frame):
    raise CellTimeout


def _run(code, cell, seconds=None):
    """Run ``code`` then ``cell`` in a fresh namespace, as a kernel would; the exception the
    cell raised, or None. Raises CellTimeout after ``seconds`` (None: no limit)."""
    namespace = {"__name__": "__main__"}
    previous = signal.signal(signal.SIGALRM, _alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds or 0)
    try:
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
            exec(compile(code, "<solution>", "exec"), namespace)
            try:
                exec(compile(cell, "<check cell>", "exec"), namespace)
            except Exception as exc:  # an AssertionError, or the mutant's own error: both red
                return exc
        return None
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def _mutant_cases():
    """(mutant path, function) for every graded function a mutant is caught on."""
    cases = []
    for exercise_id in EXERCISE_IDS:
        checks = {c.name: c.function for c in get(exercise_id).checks}
        for path in sorted(glob.glob(os.path.join(MUTANTS, f"{exercise_id}_*.py"))):
            header = HEADER.search(pathlib.Path(path).read_text())
            functions = dict.fromkeys(checks[name] for name in header.group(1).split(","))
            name = os.path.basename(path)[:-3]
            cases += [pytest.param(path, f, id=f"{name}-{f}") for f in functions]
    return cases


def _solution_cases():
    return [(eid, function) for eid in EXERCISE_IDS for function in get(eid).functions]


@pytest.mark.parametrize(("exercise_id", "function"), _solution_cases())
def test_every_graded_function_has_a_check_cell_that_passes_on_the_solution(exercise_id, function):
    cells = check_cells(exercise_id).get(function)
    assert cells, f"solutions/{exercise_id}_*.ipynb has no check cell check_{function}()"
    code = source.load(_solution(exercise_id)).source
    for cell in cells:
        assert _run(code, cell) is None, f"check_{function} fails on the solution"


@pytest.mark.parametrize(("path", "function"), _mutant_cases())
def test_check_cell_fails_on_every_mutant_the_grader_catches(path, function):
    exercise_id = os.path.basename(path)[:2]
    cells = check_cells(exercise_id).get(function)
    assert cells, f"solutions/{exercise_id}_*.ipynb has no check cell check_{function}()"
    code = source.load(_solution(exercise_id)).source + "\n" + pathlib.Path(path).read_text()
    for cell in cells:
        try:
            raised = _run(code, cell, SECONDS)
        except CellTimeout:
            pytest.fail(f"check_{function}() runs over {SECONDS} s on {os.path.basename(path)}")
        assert raised is not None, (
            f"check_{function}() passes on {os.path.basename(path)}, which the grader "
            f"catches: the student sees green, then loses points"
        )
