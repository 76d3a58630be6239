"""``exercises/`` from ``solutions/``, and the same notebooks for nbgrader and otter-grader.

:func:`build` turns every ``solutions/NN_*.ipynb`` into ``exercises/NN_*.ipynb``: each
``# BEGIN SOLUTION`` .. ``# END SOLUTION`` region becomes nbgrader's stub, outputs and
execution counts are cleared, cell ids and metadata are kept. :func:`stale` lists the
exercise files that differ from what :func:`build` would write (a test keeps it empty).

The cells are already in both tools' spelling; :func:`to_nbgrader` adds nbgrader's cell
metadata (solution cells, graded check cells with points) and :func:`to_otter` wraps each
function in otter-grader's raw ``# BEGIN QUESTION`` / ``# BEGIN TESTS`` cells. Neither
changes a cell's source.
"""

from __future__ import annotations

import copy
import glob
import json
import os
import re

from tinyrl.grading.exercises import get as get_exercise
from tinyrl.grading.source import BEGIN, cell_source, read_notebook, strip_solutions

__all__ = [
    "build",
    "stale",
    "exercise_notebook",
    "to_nbgrader",
    "to_otter",
    "dumps",
    "pairs",
    "read_notebook",
]

_CHECK_NAME = re.compile(r"^def check_(\w+)\s*\(", re.MULTILINE)


def _lines(text: str) -> list[str]:
    """A cell source as nbformat stores it: lines keeping their ``\\n``."""
    return text.splitlines(keepends=True)


def dumps(notebook: dict) -> str:
    """The JSON text of a notebook, as nbformat writes it."""
    return json.dumps(notebook, sort_keys=True, indent=1, ensure_ascii=False) + "\n"


def exercise_notebook(solution: dict) -> dict:
    """The student's version of a solution notebook (a new dict)."""
    notebook = copy.deepcopy(solution)
    for index, cell in enumerate(notebook["cells"]):
        if cell.get("cell_type") == "code":
            try:
                cell["source"] = _lines(strip_solutions(cell_source(cell)))
            except ValueError as exc:
                raise ValueError(f"cell {index}: {exc}") from None
            cell["outputs"], cell["execution_count"] = [], None
        elif BEGIN in cell_source(cell):
            raise ValueError(
                f"cell {index} ({cell.get('cell_type')}) contains {BEGIN!r}; "
                f"nbgrader and otter would take it for a solution region: "
                f"markers belong in code cells only"
            )
    return notebook


def pairs(solutions_dir, exercises_dir):
    """``(solution, exercise)`` paths for every ``NN_*.ipynb`` in ``solutions_dir``."""
    for path in sorted(glob.glob(os.path.join(solutions_dir, "[0-9][0-9]_*.ipynb"))):
        yield path, os.path.join(exercises_dir, os.path.basename(path))


def build(solutions_dir="solutions", exercises_dir="exercises") -> list[str]:
    """Write ``exercises_dir/NN_*.ipynb`` for every solution notebook; the paths written.

    A solution notebook that cannot be converted does not stop the others; the errors are
    raised together at the end, each naming its file and cell.
    """
    os.makedirs(exercises_dir, exist_ok=True)
    written, errors = [], []
    for solution, exercise in pairs(solutions_dir, exercises_dir):
        try:
            text = dumps(exercise_notebook(read_notebook(solution)))
        except ValueError as exc:
            errors.append(f"{solution}: {exc}")
            continue
        with open(exercise, "w", encoding="utf-8") as f:
            f.write(text)
        written.append(exercise)
    if errors:
        raise ValueError("\n".join(errors))
    return written


def stale(solutions_dir="solutions", exercises_dir="exercises") -> list[str]:
    """Exercise notebooks missing, different from :func:`build`'s, or without a solution."""
    problems, expected = [], set()
    for solution, exercise in pairs(solutions_dir, exercises_dir):
        expected.add(os.path.basename(exercise))
        if not os.path.exists(exercise):
            problems.append(f"{exercise}: missing")
            continue
        try:
            wanted = dumps(exercise_notebook(read_notebook(solution)))
        except ValueError as exc:
            problems.append(f"{solution}: {exc}")
            continue
        with open(exercise, encoding="utf-8") as f:
            if f.read() != wanted:
                problems.append(f"{exercise}: differs from what {solution} gives")
    for path in sorted(glob.glob(os.path.join(exercises_dir, "*.ipynb"))):
        if os.path.basename(path) not in expected:
            problems.append(f"{path}: has no solution notebook")
    return problems


def _role(cell):
    """``"solution"``, ``"check"`` or None, from the cell's tags and source."""
    tags = cell.get("metadata", {}).get("tags", [])
    if cell.get("cell_type") != "code":
        return None
    if "solution" in tags or BEGIN in cell_source(cell):
        return "solution"
    if "check" in tags or _CHECK_NAME.search(cell_source(cell)):
        return "check"
    return None


def _check_points(notebook, cell):
    """Points of a ``def check_<function>`` cell: the exercise's checks of that function."""
    match = _CHECK_NAME.search(cell_source(cell))
    exercise = get_exercise(notebook["metadata"]["tinyrl"]["exercise"])
    return float(sum(c.points for c in exercise.checks if match and c.function == match.group(1)))


def to_nbgrader(solution: dict) -> dict:
    """The solution notebook with nbgrader's metadata on solution and check cells."""
    notebook = copy.deepcopy(solution)
    for index, cell in enumerate(notebook["cells"]):
        role = _role(cell)
        if role is None:
            continue
        grade_id = cell.get("id") or f"cell-{index}"
        meta = {
            "grade": role == "check",
            "grade_id": grade_id,
            "locked": role == "check",
            "schema_version": 3,
            "solution": role == "solution",
            "task": False,
        }
        if role == "check":
            meta["points"] = _check_points(notebook, cell)
        cell.setdefault("metadata", {})["nbgrader"] = meta
    return notebook


def _raw(text, cell_id):
    """A raw cell (otter-grader's delimiters) with a stable id."""
    return {"cell_type": "raw", "id": cell_id, "metadata": {}, "source": _lines(text)}


def to_otter(solution: dict) -> dict:
    """The solution notebook in otter-grader's assign format (raw delimiter cells added).

    Each solution cell and the check cells after it form one question named after the
    checked function, worth that function's points: the solution cell sits in a
    ``# BEGIN SOLUTION`` block, the check cells in its ``# BEGIN TESTS`` block.
    """
    notebook = copy.deepcopy(solution)
    # init_cell: the student notebook's `grader = otter.Notebook(...)`, which every
    # `grader.check(...)` cell needs; generate: the autograder zip that `otter run` grades with
    config = (
        "# ASSIGNMENT CONFIG\ninit_cell: true\ncheck_all_cell: false\n"
        "export_cell: false\ngenerate: true\nrun_tests: false\n"
    )
    source, cells, i = notebook["cells"], [_raw(config, "otter-config")], 0
    while i < len(source):
        j = i + 1
        while j < len(source) and _role(source[j]) == "check":
            j += 1
        if _role(source[i]) == "solution" and j > i + 1:
            name = _CHECK_NAME.search(cell_source(source[i + 1])).group(1)
            points = _check_points(notebook, source[i + 1])
            key = f"otter-{name}"
            cells += [
                _raw(f"# BEGIN QUESTION\nname: {name}\npoints: {points:g}", key + "-q"),
                _raw("# BEGIN SOLUTION", key + "-s"),
                source[i],
                _raw("# END SOLUTION", key + "-s-end"),
                _raw("# BEGIN TESTS", key + "-t"),
                *source[i + 1 : j],
                _raw("# END TESTS", key + "-t-end"),
                _raw("# END QUESTION", key + "-q-end"),
            ]
            i = j
        else:
            cells.append(source[i])
            i += 1
    notebook["cells"] = cells
    return notebook
