"""exercises/ is what ``tinyrl exercises build`` writes; the stub rule is nbgrader's; the same
cells work under nbgrader (ClearSolutions gives our stubs) and otter-grader (otter assign)."""

import glob
import json
import os
import pathlib
import subprocess
import sys

import pytest

from tinyrl.cli import main
from tinyrl.grading import pipeline
from tinyrl.grading.exercises import discover, get
from tinyrl.grading.source import cell_source, read_notebook, strip_solutions

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SOLUTIONS = sorted(glob.glob(os.path.join(ROOT, "solutions", "[0-9][0-9]_*.ipynb")))
IDS = [os.path.basename(p)[:2] for p in SOLUTIONS]


def test_exercises_folder_is_what_build_writes():
    problems = pipeline.stale(os.path.join(ROOT, "solutions"), os.path.join(ROOT, "exercises"))
    assert problems == [], "\n".join(problems) + "\nrun `tinyrl exercises build`"


def test_every_exercise_module_has_a_solution_notebook():
    assert sorted(discover()) == IDS


def test_build_then_check_round_trip(tmp_path, capsys):
    solutions, exercises = tmp_path / "solutions", tmp_path / "exercises"
    solutions.mkdir()
    source = SOLUTIONS[0]
    (solutions / os.path.basename(source)).write_text(pathlib.Path(source).read_text())
    args = ["--solutions", str(solutions), "--exercises", str(exercises)]
    assert main(["exercises", "check", *args]) == 1  # missing
    assert main(["exercises", "build", *args]) == 0
    assert main(["exercises", "check", *args]) == 0
    target = exercises / os.path.basename(source)
    target.write_text(target.read_text().replace("NotImplementedError", "pass  "))
    (exercises / "99_extra.ipynb").write_text("{}")
    assert main(["exercises", "check", *args]) == 1
    out = capsys.readouterr().out
    assert "differs from what" in out and "99_extra.ipynb: has no solution notebook" in out


@pytest.mark.parametrize("path", SOLUTIONS, ids=IDS)
def test_stubs_replace_exactly_the_marked_regions(path):
    notebook = read_notebook(path)
    stub = pipeline.exercise_notebook(notebook)
    assert [c.get("id") for c in stub["cells"]] == [c.get("id") for c in notebook["cells"]]
    assert stub["metadata"] == notebook["metadata"]
    regions = 0
    for before, after in zip(notebook["cells"], stub["cells"]):
        text = cell_source(before)
        if "# BEGIN SOLUTION" in text:
            regions += 1
            assert "###" not in text, "use a single '#' before BEGIN/END SOLUTION"
            assert "raise NotImplementedError()" in cell_source(after)
            assert "BEGIN SOLUTION" not in cell_source(after)
        if after["cell_type"] == "code":
            assert after["outputs"] == [] and after["execution_count"] is None
    assert regions >= len(get(os.path.basename(path)[:2]).functions)


def test_strip_solutions_errors_name_the_line():
    with pytest.raises(ValueError, match="line 3: nested"):
        strip_solutions("# BEGIN SOLUTION\nx\n# BEGIN SOLUTION\n# END SOLUTION")
    with pytest.raises(ValueError, match="line 1: 'END SOLUTION' without"):
        strip_solutions("# END SOLUTION")
    with pytest.raises(ValueError, match="without a matching"):
        strip_solutions("    # BEGIN SOLUTION\n    x = 1")


def test_markers_in_markdown_are_refused():
    notebook = {
        "cells": [
            {
                "cell_type": "markdown",
                "metadata": {},
                "source": "write it between `# BEGIN SOLUTION` and the end",
            }
        ],
        "metadata": {},
    }
    with pytest.raises(ValueError, match="cell 0 \\(markdown\\).*code cells only"):
        pipeline.exercise_notebook(notebook)


@pytest.mark.parametrize("path", SOLUTIONS, ids=IDS)
def test_nbgrader_clear_solutions_gives_our_stubs(path):
    pytest.importorskip("nbgrader", reason='nbgrader: in the ci extra (pip install ".[ci]")')
    import nbformat
    from nbgrader.preprocessors import ClearSolutions

    marked = pipeline.to_nbgrader(read_notebook(path))
    cleared, _ = ClearSolutions().preprocess(
        nbformat.reads(pipeline.dumps(marked), as_version=4), {}
    )
    ours = pipeline.exercise_notebook(read_notebook(path))
    assert [c.source for c in cleared.cells] == [cell_source(c) for c in ours["cells"]]
    graded = [
        c["metadata"]["nbgrader"]
        for c in marked["cells"]
        if c["metadata"].get("nbgrader", {}).get("grade")
    ]
    assert sum(m["points"] for m in graded) == get(os.path.basename(path)[:2]).max_score, (
        "every graded function needs a check cell named def check_<function>()"
    )


@pytest.mark.parametrize("path", SOLUTIONS, ids=IDS)
def test_otter_parses_the_markers(path):
    pytest.importorskip("otter", reason='otter-grader: in the ci extra (pip install ".[ci]")')
    from otter.assign.solutions import replace_solutions

    for cell in read_notebook(path)["cells"]:
        text = cell_source(cell)
        if "# BEGIN SOLUTION" in text:
            stripped = "\n".join(replace_solutions(text.split("\n"), "python"))
            ours = strip_solutions(text)
            outside = [
                line
                for line in ours.split("\n")
                if "YOUR CODE HERE" not in line and "NotImplementedError" not in line
            ]
            assert [line for line in stripped.split("\n") if line.strip() != "..."] == outside


def test_otter_assign_builds_the_student_notebook_and_an_autograder_that_works(tmp_path):
    pytest.importorskip("otter", reason='otter-grader: in the ci extra (pip install ".[ci]")')
    assert (
        main(
            [
                "exercises",
                "export",
                "--tool",
                "otter",
                "--out",
                str(tmp_path),
                "--solutions",
                os.path.join(ROOT, "solutions"),
            ]
        )
        == 0
    )
    master = tmp_path / os.path.basename(SOLUTIONS[0])
    result = subprocess.run(
        [sys.executable, "-m", "otter", "assign", str(master), str(tmp_path / "dist")],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert result.returncode == 0, result.stderr[-2000:]
    student = json.loads((tmp_path / "dist" / "student" / master.name).read_text())
    sources = [cell_source(c) for c in student["cells"]]
    assert not any("BEGIN SOLUTION" in s for s in sources)
    exercise = get(master.name[:2])
    tests = json.loads((tmp_path / "dist" / "autograder" / master.name).read_text())
    otter_tests = tests["metadata"]["otter"]["tests"]
    assert sorted(otter_tests) == sorted(exercise.functions)
    assert sum(t["points"] for t in otter_tests.values()) == exercise.max_score
    # init_cell: the student notebook creates the `grader` its check cells use
    assert any("otter.Notebook(" in s for s in sources)
    # generate: the autograder zip, with which otter grades the solution 100 % and the stub 0
    from otter.api import grade_submission

    (autograder,) = (tmp_path / "dist" / "autograder").glob("*.zip")
    full = grade_submission(SOLUTIONS[0], str(autograder), quiet=True)
    stub = grade_submission(
        str(tmp_path / "dist" / "student" / master.name), str(autograder), quiet=True
    )
    assert (full.total, full.possible) == (exercise.max_score, exercise.max_score)
    assert stub.total == 0


@pytest.mark.parametrize("path", SOLUTIONS, ids=IDS)
def test_check_cells_pass_on_the_solution_and_write_nothing_to_stderr(
    path, tmp_path, monkeypatch, capfd
):
    """nbgrader scores a cell that writes to stderr as failed; the check cells must be quiet."""
    from tinyrl.grading.source import is_check_cell, python_lines

    monkeypatch.chdir(tmp_path)
    namespace = {"__name__": "__main__"}
    cells = [
        c
        for c in read_notebook(path)["cells"]
        if c["cell_type"] == "code" and "tinyrl.grading" not in cell_source(c)
    ]
    assert any(is_check_cell(c) for c in cells)
    for index, cell in enumerate(cells):
        code = "\n".join(python_lines(cell_source(cell)))
        exec(compile(code, f"{os.path.basename(path)} code cell {index}", "exec"), namespace)
        if is_check_cell(cell):
            assert capfd.readouterr().err == "", f"code cell {index} wrote to stderr"


def test_export_without_solutions_fails_loudly(tmp_path, capsys):
    args = ["--solutions", str(tmp_path / "none"), "--out", str(tmp_path / "out")]
    for tool in ("nbgrader", "otter", "gradescope"):
        assert main(["exercises", "export", "--tool", tool, *args]) == 1
        assert "no solution notebooks" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()
