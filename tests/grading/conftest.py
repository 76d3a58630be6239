"""Shared fixtures of the grader tests: the exercises, their solutions, and submissions
made by appending a few functions to a solution's code."""

import glob
import os

import pytest

from tinyrl.grading import source

# mutants are submissions, not tests (a name like 03_..._at_test.py would be collected)
collect_ignore_glob = ["mutants/*", "hostile/*"]

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def _solution_path(exercise_id):
    paths = glob.glob(os.path.join(ROOT, "solutions", f"{exercise_id}_*.ipynb"))
    assert len(paths) == 1, f"expected one solutions/{exercise_id}_*.ipynb; found {paths}"
    return paths[0]


@pytest.fixture
def solution_path():
    """``solution_path("01")``: the path of ``solutions/01_*.ipynb``."""
    return _solution_path


@pytest.fixture
def submit(tmp_path):
    """``submit(name, code, exercise="01", base=True)``: write a .py submission whose source is
    the exercise's solution (if ``base``) followed by ``code``; returns its path."""

    def write(name, code, exercise="01", base=True):
        text = f"# tinyrl-exercise: {exercise}\n"
        if base:
            text += source.load(_solution_path(exercise)).source + "\n"
        text += code
        path = tmp_path / f"{name}.py"
        path.write_text(text)
        return str(path)

    return write
