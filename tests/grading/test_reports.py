"""Reports: Gradescope's results.json fields, the table, and a folder of 20 mixed
submissions graded two at a time whose CSV equals the single-submission scores."""

import csv
import glob
import json
import os
import shutil

from tinyrl.cli import main
from tinyrl.grading import grade
from tinyrl.grading.report import csv_summary, gradescope

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MUTANTS = os.path.join(ROOT, "tests", "grading", "mutants")

# Gradescope's autograder specification: the keys of results.json and of each test
TOP_KEYS = {
    "score",
    "execution_time",
    "output",
    "output_format",
    "test_output_format",
    "test_name_format",
    "visibility",
    "stdout_visibility",
    "extra_data",
    "tests",
    "leaderboard",
}
TEST_KEYS = {
    "score",
    "max_score",
    "status",
    "name",
    "name_format",
    "number",
    "output",
    "output_format",
    "tags",
    "visibility",
    "extra_data",
}
VISIBILITY = {"hidden", "after_due_date", "after_published", "visible"}


def _validate_gradescope(results):
    assert set(results) <= TOP_KEYS and "tests" in results
    assert isinstance(results["score"], (int, float))
    assert results["visibility"] in VISIBILITY and results["stdout_visibility"] in VISIBILITY
    for test in results["tests"]:
        assert set(test) <= TEST_KEYS
        assert isinstance(test["name"], str) and isinstance(test["output"], str)
        assert isinstance(test["score"], (int, float))
        assert isinstance(test["max_score"], (int, float))
        assert 0 <= test["score"] <= test["max_score"]
        assert test["visibility"] in VISIBILITY and test["status"] in {"passed", "failed"}
    assert abs(sum(t["score"] for t in results["tests"]) - results["score"]) < 1e-9


def test_gradescope_results_json_from_the_cli(tmp_path, capsys):
    mutant = tmp_path / "sigmoid_prime_at_z.py"
    mutant.write_text(
        "# tinyrl-exercise: 02\nimport numpy as np\ndef sigmoid_prime(Z):\n    return Z * (1 - Z)\n"
    )
    out = tmp_path / "results.json"
    assert main(["grade", str(mutant), "--gradescope", str(out)]) == 0
    results = json.loads(out.read_text())
    _validate_gradescope(results)
    assert results["score"] == 0 and len(results["tests"]) == 6
    test = next(t for t in results["tests"] if t["name"].startswith("sigmoid_prime"))
    assert "taken at z instead of at the activation" in test["output"]
    assert "Your output" in test["output"] and "Expected" not in test["output"]
    assert "Exercise 02: Backprop" in capsys.readouterr().out


def test_table_shows_points_status_and_feedback():
    report = grade(os.path.join(ROOT, "exercises", "01_perceptrons.ipynb"))
    text = report.table()
    assert "total" in text and "0/10" in text and "TODO" in text
    assert "perceptron_output is not implemented yet" in text
    assert repr(report) == "<Report exercise 01 01_perceptrons.ipynb: 0/10>"
    _validate_gradescope(gradescope(report))


def _mixed_folder(folder):
    """20 submissions: solutions, stubs, mutants and adversarial code of exercises 01, 02."""
    for ex in ("01", "02"):
        for kind in ("solutions", "exercises"):
            src = glob.glob(os.path.join(ROOT, kind, f"{ex}_*.ipynb"))[0]
            shutil.copy(src, folder / f"{kind}_{os.path.basename(src)}")
    mutants = sorted(glob.glob(os.path.join(MUTANTS, "0[12]_*.py")))[::3][:10]
    for path in mutants:  # a mutant alone: other functions missing
        shutil.copy(path, folder / os.path.basename(path))
    hostile = {
        "loop": "def nand(X):\n    while True:\n        pass\n",
        "exit": "import os\nos._exit(1)\n",
        "segfault": "import ctypes\ndef sigmoid(Z):\n    ctypes.string_at(0)\n",
        "reference": "from tinyrl.nn import xor_circuit as xor\n",
        "fake_score": "print('Score: 10/10')\ndef nand(X):\n    return 1 - X[:, 0] * X[:, 1]\n",
        "broken": "def sigmoid(Z)\n    return Z\n",
    }
    for name, code in hostile.items():
        exercise = "02" if "sigmoid" in code else "01"
        (folder / f"{name}.py").write_text(f"# tinyrl-exercise: {exercise}\n{code}")
    assert len(list(folder.iterdir())) == 20


def test_folder_csv_equals_single_submission_scores(tmp_path, capsys):
    folder = tmp_path / "submissions"
    folder.mkdir()
    _mixed_folder(folder)
    summary = tmp_path / "summary.csv"
    assert main(["grade", str(folder), "--jobs", "2", "--timeout", "1", "--csv", str(summary)]) == 0
    assert "20 submissions graded" in capsys.readouterr().out
    rows = list(csv.DictReader(summary.open()))
    assert len(rows) == 20
    for row in rows:
        single = grade(str(folder / row["submission"]), timeout=1)
        assert float(row["score"]) == single.score, row["submission"]
        assert row["seed"] == str(single.seed)
        for check in single.checks:
            assert float(row[check.name]) == check.score, (row["submission"], check.name)
    by_name = {r["submission"]: r for r in rows}
    assert float(by_name["solutions_01_perceptrons.ipynb"]["score"]) == 10
    assert float(by_name["solutions_02_backprop.ipynb"]["score"]) == 8
    assert float(by_name["fake_score.py"]["score"]) == 1  # its nand is right
    assert "SyntaxError" in by_name["broken.py"]["import_error"]
    assert csv_summary([]).startswith("submission,student_id,exercise,seed,score")


def test_every_check_status_has_a_mark_and_prints_as_its_value():
    from tinyrl.grading.grader import CheckStatus
    from tinyrl.grading.report import _MARK

    assert set(_MARK) == set(CheckStatus)
    assert str(CheckStatus.UNIMPLEMENTED) == f"{CheckStatus.UNIMPLEMENTED}" == "unimplemented"
    assert CheckStatus("pass") is CheckStatus.PASS == "pass"
