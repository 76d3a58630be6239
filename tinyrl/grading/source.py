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

import ast
import json
import os
import re
from dataclasses import dataclass

from tinyrl.grading.parsing import parse

BEGIN, END = "BEGIN SOLUTION", "END SOLUTION"
STUB = ("# YOUR CODE HERE", "raise NotImplementedError()")
_CHECK_NAME = re.compile(r"^(check|test)_\w+$")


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
    lines : tuple of (str, int)
        For each line of ``source`` (1-based index - 1), its cell as the student sees it
        (``"cell [7]"``: the execution count Jupyter shows beside a cell that ran;
        ``"code cell 4"``: the fourth code cell, counting from 1 and skipping markdown, for
        a cell that never ran) and its line in that cell; empty for a ``.py`` file, whose
        lines are its own.
    """

    name: str
    source: str
    exercise: str | None = None
    lines: tuple = ()

    def where(self, lineno):
        """``"cell [7], line 2"`` or ``"code cell 4, line 2"`` (notebook; see ``lines``) or
        ``"line 12"`` for a line of ``source``."""
        if lineno is None:
            return ""
        if self.lines and 1 <= lineno <= len(self.lines):
            cell, line = self.lines[lineno - 1]
            return f"{cell}, line {line}" if cell is not None else f"line {lineno}"
        return f"line {lineno}"


def cell_source(cell) -> str:
    source = cell.get("source", "")
    return "".join(source) if isinstance(source, list) else str(source)


def _is_grader_import(node) -> bool:
    if isinstance(node, ast.ImportFrom):
        return (node.module or "").startswith("tinyrl.grading") and node.level == 0
    if isinstance(node, ast.Import):
        return all(a.name.startswith("tinyrl.grading") for a in node.names)
    return False


def _is_check_call(node) -> bool:
    """``check()``, ``check_xor()``, ``tinyrl.grading.check(...)``: a bare call statement."""
    if not (isinstance(node, ast.Expr) and isinstance(node.value, ast.Call)):
        return False
    func = node.value.func
    name = func.id if isinstance(func, ast.Name) else getattr(func, "attr", "")
    return name == "check" or bool(_CHECK_NAME.match(name))


def is_check_cell(cell) -> bool:
    """A cell the grader skips: tagged ``check``, or made of check statements only.

    By structure, not by text: every top-level statement is a ``def check_*`` / ``test_*``,
    an import from ``tinyrl.grading``, or a bare call of ``check()`` or a ``check_*``
    function. A comment or a string that mentions them changes nothing, and a cell that
    also defines something else is graded.
    """
    tags = cell.get("metadata", {}).get("tags", [])
    if "check" in tags:
        return True
    try:
        body = parse("\n".join(python_lines(cell_source(cell)))).body
    except (SyntaxError, ValueError, RecursionError, MemoryError):
        return False  # graded: the student sees the syntax error
    return bool(body) and all(
        (isinstance(n, ast.FunctionDef) and _CHECK_NAME.match(n.name))
        or _is_grader_import(n)
        or _is_check_call(n)
        for n in body
    )


def python_lines(source):
    """The cell's lines with IPython magics (``%``, ``!``) commented out."""
    return [
        "# " + line if line.lstrip().startswith(("%", "!")) else line for line in source.split("\n")
    ]


def read_notebook(path) -> dict:
    """The notebook at ``path`` as a dict, after checking the parts the grader reads.

    A file that is not a notebook (a JSON list, ``{"cells": 5}``, a cell whose ``source``
    is a number, ...) is one ``ValueError``, ``"<path> is not a Jupyter notebook: ..."``,
    which the batch grader turns into a score of 0 for that file alone.
    """
    with open(path, encoding="utf-8") as f:
        try:
            notebook = json.load(f)
        except RecursionError:  # nested too deep for the JSON parser
            raise ValueError(f"{path} is not a Jupyter notebook: JSON nested too deep") from None
    problem = _problem(notebook)
    if problem:
        raise ValueError(f"{path} is not a Jupyter notebook: {problem}")
    return notebook


def _expected(part: str, what: str, value) -> str:
    """``"expected 'cells' to be a list, got int 5"``: one problem of a notebook."""
    try:
        text = json.dumps(value)
    except (RecursionError, ValueError):
        text = "..."
    if len(text) > 40:
        text = text[:37] + "..."
    return f"expected {part} to be {what}, got {type(value).__name__} {text}"


def _is_strings(value) -> bool:
    return isinstance(value, list) and all(isinstance(v, str) for v in value)


def _problem(notebook) -> str | None:
    """What makes ``notebook`` (parsed JSON) unfit to grade, or None if it is fine.

    Checked: a JSON object with a list of ``cells``; each cell an object whose
    ``cell_type`` is a string, ``source`` a string or a list of strings, ``metadata`` an
    object and ``metadata.tags`` a list of strings; the notebook's ``metadata`` an object,
    ``metadata.tinyrl`` an object and ``metadata.tinyrl.exercise`` a string (each if there).
    """
    if not isinstance(notebook, dict):
        return _expected("the file", "a JSON object with 'cells'", notebook)
    if "cells" not in notebook:
        return "no 'cells'"
    if not isinstance(notebook["cells"], list):
        return _expected("'cells'", "a list", notebook["cells"])
    for index, cell in enumerate(notebook["cells"]):
        if not isinstance(cell, dict):
            return _expected(f"cell {index}", "a JSON object", cell)
        source, metadata = cell.get("source", ""), cell.get("metadata", {})
        if not isinstance(cell.get("cell_type"), str):
            return _expected(f"cell {index}'s 'cell_type'", "a string", cell.get("cell_type"))
        if not (isinstance(source, str) or _is_strings(source)):
            return _expected(f"cell {index}'s 'source'", "a string or a list of strings", source)
        if not isinstance(metadata, dict):
            return _expected(f"cell {index}'s 'metadata'", "an object", metadata)
        if not _is_strings(metadata.get("tags", [])):
            return _expected(
                f"cell {index}'s 'metadata.tags'", "a list of strings", metadata["tags"]
            )
    metadata = notebook.get("metadata", {})
    if not isinstance(metadata, dict):
        return _expected("'metadata'", "an object", metadata)
    tinyrl = metadata.get("tinyrl", {})
    if not isinstance(tinyrl, dict):
        return _expected("'metadata.tinyrl'", "an object", tinyrl)
    if not isinstance(tinyrl.get("exercise", ""), str):
        return _expected("'metadata.tinyrl.exercise'", "a string", tinyrl["exercise"])
    return None


def from_cells(cells, name, exercise=None) -> Submission:
    """Join the code cells (minus check cells) of a notebook into one Submission."""
    out, where, ordinal = [], [], 0
    for cell in cells:
        if cell.get("cell_type") != "code":
            continue
        ordinal += 1
        if is_check_cell(cell):
            continue
        count = cell.get("execution_count")
        label = f"cell [{count}]" if type(count) is int else f"code cell {ordinal}"
        out.append(f"# --- {label} ---")
        where.append((None, None))
        for i, line in enumerate(python_lines(cell_source(cell)), start=1):
            out.append(line)
            where.append((label, i))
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
