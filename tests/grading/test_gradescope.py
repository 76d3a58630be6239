"""The Gradescope bundle, end to end: export the zip, unpack it into a fake ``/autograder``
layout in a temporary folder, run its ``run_autograder`` as Gradescope would."""

import json
import os
import shutil
import subprocess
import sys
import zipfile

from tinyrl.cli import main
from tinyrl.grading.gradescope import find_submission, submitter_id

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SECRET = "course-secret-for-the-test"


def _layout(tmp_path, bundle, notebook, users):
    root = tmp_path / "autograder"
    shutil.rmtree(root, ignore_errors=True)
    (root / "submission").mkdir(parents=True)
    with zipfile.ZipFile(bundle) as archive:
        archive.extractall(root / "source")
    shutil.copy(notebook, root / "submission" / "my work.ipynb")
    metadata = {"id": 1, "assignment": {"title": "PS1"}, "users": users}
    (root / "submission_metadata.json").write_text(json.dumps(metadata))
    return root


def _run_autograder(root):
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "TINYRL_GRADING_SECRET")}
    env.update(AUTOGRADER_ROOT=str(root), TINYRL_PYTHON=sys.executable)
    done = subprocess.run(
        ["bash", str(root / "source" / "run_autograder")],
        env=env,
        cwd=root,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    return json.loads((root / "results" / "results.json").read_text()), done.stdout, env


def test_the_bundle_grades_a_submission_in_a_fake_autograder_layout(tmp_path):
    out = tmp_path / "bundles"
    argv = ["exercises", "export", "--tool", "gradescope", "--out", str(out)]
    argv += ["--solutions", os.path.join(ROOT, "solutions"), "--secret", SECRET]
    assert main(argv) == 0
    bundle = out / "01_perceptrons.zip"
    with zipfile.ZipFile(bundle) as archive:
        names = set(archive.namelist())
        modes = {i.filename: i.external_attr >> 16 for i in archive.infolist()}
        assert archive.read("secret.txt").decode().strip() == SECRET
    assert {"setup.sh", "run_autograder", "requirements.txt", "secret.txt"} <= names
    assert "tinyrl-src/tinyrl/grading/grader.py" in names
    assert not any(n.startswith(("solutions/", "exercises/")) for n in names)
    assert modes["run_autograder"] & 0o111 and modes["setup.sh"] & 0o111
    assert "bubblewrap" in archive_text(bundle, "setup.sh")

    solution = os.path.join(ROOT, "solutions", "01_perceptrons.ipynb")
    root = _layout(tmp_path, bundle, solution, [{"id": 4242, "name": "A", "email": "a@x"}])
    results, log, env = _run_autograder(root)
    assert results["score"] == 10 and len(results["tests"]) == 6
    assert all(t["status"] == "passed" for t in results["tests"])
    assert SECRET not in json.dumps(results) + log
    assert "no instructor secret" not in log  # the bundle's secret salted the inputs
    # the bundle's own copy of tinyrl did the grading
    where = subprocess.run(
        [sys.executable, "-c", "import tinyrl; print(tinyrl.__file__)"],
        env={**env, "PYTHONPATH": str(root / "source" / "tinyrl-src")},
        cwd=root / "source",
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    assert where.startswith(str(root / "source" / "tinyrl-src"))

    stub = os.path.join(ROOT, "exercises", "01_perceptrons.ipynb")
    root = _layout(tmp_path, bundle, stub, [{"id": 4242}])
    results, _, _ = _run_autograder(root)
    assert results["score"] == 0 and all(t["status"] == "failed" for t in results["tests"])


def archive_text(bundle, name):
    with zipfile.ZipFile(bundle) as archive:
        return archive.read(name).decode()


def test_a_broken_submission_still_writes_results(tmp_path):
    out = tmp_path / "bundles"
    argv = ["exercises", "export", "--tool", "gradescope", "--out", str(out)]
    assert main([*argv, "--solutions", os.path.join(ROOT, "solutions")]) == 0
    broken = tmp_path / "broken.ipynb"
    broken.write_text("{not json")
    root = _layout(tmp_path, out / "01_perceptrons.zip", broken, [{"id": 7}])
    results, _, _ = _run_autograder(root)
    assert results["score"] == 0 and "could not be read" in results["tests"][0]["output"]


def test_group_ids_and_the_submission_file():
    assert submitter_id({"users": [{"id": 9}, {"id": 12}]}) == "12+9"
    import pytest

    with pytest.raises(ValueError, match="expected 'users' with ids"):
        submitter_id({"users": []})


def test_find_submission_prefers_the_exercise_notebook(tmp_path):
    (tmp_path / "notes.ipynb").write_text("{}")
    (tmp_path / "01_perceptrons.ipynb").write_text("{}")
    assert find_submission(tmp_path, "01_perceptrons").endswith("01_perceptrons.ipynb")


def test_tinyrl_grade_on_gradescope_takes_the_submitters_id(tmp_path, monkeypatch):
    """Every student's file has the same name there: the id must come from the metadata."""
    import csv

    (tmp_path / "submission_metadata.json").write_text(json.dumps({"users": [{"id": 31}]}))
    monkeypatch.setenv("AUTOGRADER_ROOT", str(tmp_path))
    out = tmp_path / "s.csv"
    solution = os.path.join(ROOT, "solutions", "01_perceptrons.ipynb")
    assert main(["grade", solution, "--csv", str(out)]) == 0
    (row,) = csv.DictReader(out.open())
    assert row["student_id"] == "31" and row["score"] == "10"
