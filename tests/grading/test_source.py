"""Submissions that are not notebooks: one clear reason and a score of 0 for that file alone."""

import pathlib

import pytest

from tinyrl.grading.batch import grade_folder, grade_one
from tinyrl.grading.source import read_notebook

MALFORMED = {
    '{"cells": 5}': "expected 'cells' to be a list, got int 5",
    '{"cells": [5]}': "expected cell 0 to be a JSON object, got int 5",
    '{"cells": [{"cell_type": 3}]}': "expected cell 0's 'cell_type' to be a string, got int 3",
    '{"cells": [{"cell_type": "code", "source": 7}]}': (
        "expected cell 0's 'source' to be a string or a list of strings, got int 7"
    ),
    '{"cells": [{"cell_type": "code", "source": ["x = 1", 2]}]}': (
        "expected cell 0's 'source' to be a string or a list of strings, got list [\"x = 1\", 2]"
    ),
    '{"cells": [{"cell_type": "code", "metadata": []}]}': (
        "expected cell 0's 'metadata' to be an object, got list []"
    ),
    '{"cells": [{"cell_type": "code", "metadata": {"tags": "check"}}]}': (
        "expected cell 0's 'metadata.tags' to be a list of strings, got str \"check\""
    ),
    '{"cells": [], "metadata": 5}': "expected 'metadata' to be an object, got int 5",
    '{"cells": [], "metadata": {"tinyrl": 5}}': (
        "expected 'metadata.tinyrl' to be an object, got int 5"
    ),
    '{"cells": [], "metadata": {"tinyrl": {"exercise": 4}}}': (
        "expected 'metadata.tinyrl.exercise' to be a string, got int 4"
    ),
    "[1, 2]": "expected the file to be a JSON object with 'cells', got list [1, 2]",
    '"cells"': "expected the file to be a JSON object with 'cells', got str \"cells\"",
    '{"nbformat": 4}': "no 'cells'",
    "[" * 100_000: "JSON nested too deep",
}


@pytest.mark.parametrize("text", MALFORMED, ids=lambda t: t[:40])
def test_a_malformed_notebook_is_one_value_error_naming_the_file(tmp_path, text):
    path = tmp_path / "alice.ipynb"
    path.write_text(text)
    with pytest.raises(ValueError) as info:
        read_notebook(path)
    assert str(info.value) == f"{path} is not a Jupyter notebook: {MALFORMED[text]}"


@pytest.mark.parametrize("text", MALFORMED, ids=lambda t: t[:40])
def test_grade_one_gives_a_report_with_the_reason_not_a_crash(tmp_path, text):
    """These raised TypeError, AttributeError or RecursionError out of grade_one."""
    path = tmp_path / "alice.ipynb"
    path.write_text(text)
    report = grade_one(path, exercise="01")
    assert report.score == 0 and report.student_id == "alice"
    assert report.import_error == f"ValueError: {path} is not a Jupyter notebook: {MALFORMED[text]}"
    assert report.checks and all(c.score == 0 and c.status == "error" for c in report.checks)
    assert all("your file could not be read: ValueError: " in c.feedback for c in report.checks)


def test_one_malformed_notebook_does_not_stop_the_folder(tmp_path, submit):
    """The others are graded as usual: the solution keeps its full score."""
    folder = tmp_path / "submissions"
    folder.mkdir()
    for name, text in [("bob", '{"cells": [5]}'), ("carol", '{"cells": 5}')]:
        (folder / f"{name}.ipynb").write_text(text)
    solution = submit("alice", "")
    (folder / "alice.py").write_text(pathlib.Path(solution).read_text())
    reports = grade_folder(str(folder), jobs=2)
    assert [r.student_id for r in reports] == ["alice", "bob", "carol"]
    assert reports[0].score == 10 and reports[0].import_error is None
    assert reports[1].score == reports[2].score == 0
    assert (
        "is not a Jupyter notebook: expected cell 0 to be a JSON object" in reports[1].import_error
    )
