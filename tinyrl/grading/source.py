"""Submissions as Python source: notebook cells joined, check cells skipped, stubs made.

A solution notebook (``solutions/NN_topic.ipynb``) carries ``metadata.tinyrl.exercise``
(``"01"``) and ``metadata.tinyrl.points``; each student part sits between ``# BEGIN SOLUTION``
and ``# END SOLUTION`` in a cell tagged ``solution``; check cells (``def check_...`` and its
call, tagged ``check``) and any cell calling ``tinyrl.grading.check()`` are skipped when
grading, so a failing assert cannot stop the rest of the submission from loading.

The stub rule is nbgrader's ``ClearSolutions``: the marked region becomes
``# YOUR CODE HERE`` / ``raise NotImplementedError()`` at the marker's indentation.
"""

from __future__ import annotations

import json
import os
import re
from dataclasses import dataclass

BEGIN, END = "BEGIN SOLUTION", "END SOLUTION"
STUB = ("# YOUR CODE HERE", "raise NotImplementedError()")
_CHECK_CELL = re.compile(r"\A(\s*#[^\n]*\n)*\s*def (check|test)_\w+\s*\(")
_GRADER_CALL = re.compile(r"tinyrl\.grading|(^|\W)check\s*\(", re.MULTILINE)


@dataclass(frozen=True)
class Submission:
    """A submission as one module.

    Attributes
    ----------
    name : str
        File name, used for the default student id.
    source : str
        Python source of the graded cells, joined.
    exercise : str or None
        From the notebook's metadata, if there.
    lines : tuple of (int, int)
        For each line of ``source`` (1-based index - 1), its cell index and line in that
        cell; empty for a ``.py`` file, whose lines are its own.
    """

    name: str
    source: str
    exercise: str | None = None
    lines: tuple = ()

    def where(self, lineno):
        """``"cell 4, line 2"`` (notebook) or ``"line 12"`` for a line of ``source``."""
        if lineno is None:
            return ""
        if self.lines and 1 <= lineno <= len(self.lines):
            cell, line = self.lines[lineno - 1]
            return f"cell {cell}, line {line}" if cell is not None else f"line {lineno}"
        return f"line {lineno}"


def cell_source(cell) -> str:
    source = cell.get("source", "")
    return "".join(source) if isinstance(source, list) else str(source)


def is_check_cell(cell) -> bool:
    """A cell the grader skips: tagged ``check``, a ``def check_*`` cell, or a grader call."""
    tags = cell.get("metadata", {}).get("tags", [])
    source = cell_source(cell)
    return "check" in tags or bool(_CHECK_CELL.match(source)) or bool(_GRADER_CALL.search(source))


def python_lines(source):
    """The cell's lines with IPython magics (``%``, ``!``) commented out."""
    return [
        "# " + line if line.lstrip().startswith(("%", "!")) else line for line in source.split("\n")
    ]


def read_notebook(path) -> dict:
    with open(path, encoding="utf-8") as f:
        notebook = json.load(f)
    if not isinstance(notebook, dict) or "cells" not in notebook:
        raise ValueError(f"{path} is not a Jupyter notebook (no 'cells')")
    return notebook


def from_cells(cells, name, exercise=None) -> Submission:
    """Join the code cells (minus check cells) of a notebook into one Submission."""
    out, where = [], []
    for index, cell in enumerate(cells):
        if cell.get("cell_type") != "code" or is_check_cell(cell):
            continue
        out.append(f"# --- cell {index} ---")
        where.append((None, None))
        for i, line in enumerate(python_lines(cell_source(cell)), start=1):
            out.append(line)
            where.append((index, i))
    return Submission(name, "\n".join(out) + "\n", exercise, tuple(where))


def load(path) -> Submission:
    """Read a ``.ipynb`` or ``.py`` submission (``path``: str or ``pathlib.Path``)."""
    path = os.fspath(path)
    name = os.path.basename(path)
    if path.endswith(".ipynb"):
        notebook = read_notebook(path)
        exercise = notebook.get("metadata", {}).get("tinyrl", {}).get("exercise")
        return from_cells(notebook["cells"], name, exercise)
    if path.endswith(".py"):
        with open(path, encoding="utf-8", errors="replace") as f:
            source = f.read()
        match = re.search(r"^# tinyrl-exercise: (\d\d)\b", source, re.MULTILINE)
        return Submission(name, source, match.group(1) if match else None)
    raise ValueError(f"a submission must be a .ipynb or .py file; got {path!r}")


def strip_solutions(source: str) -> str:
    """Replace each ``BEGIN SOLUTION`` .. ``END SOLUTION`` region by the stub.

    >>> solution = "def f(x):\\n    # BEGIN SOLUTION\\n    return x\\n    # END SOLUTION"
    >>> print(strip_solutions(solution))
    def f(x):
        # YOUR CODE HERE
        raise NotImplementedError()
    """
    out, inside = [], False
    for number, line in enumerate(source.split("\n"), start=1):
        if BEGIN in line:
            if inside:
                raise ValueError(f"line {number}: nested {BEGIN!r} (missing {END!r}?)")
            inside = True
            indent = re.match(r"\s*", line).group(0)
            out.extend(indent + stub for stub in STUB)
        elif END in line:
            if not inside:
                raise ValueError(f"line {number}: {END!r} without {BEGIN!r}")
            inside = False
        elif not inside:
            out.append(line)
    if inside:
        raise ValueError(f"{BEGIN!r} without a matching {END!r}")
    return "\n".join(out)
