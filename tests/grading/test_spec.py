"""The pieces: checks validate their arguments, seeds are per student, comparisons explain
without revealing, the exercise is inferred, check() grades like ``tinyrl grade``, and
exercise 02's reference passes tinyrl's gradient check."""

import copy
import os

import numpy as np
import pytest

from tinyrl.cli import main
from tinyrl.grading import Check, Exercise, allclose, check, grade
from tinyrl.grading.exercises import discover, get, infer
from tinyrl.grading.grader import derive_seed
from tinyrl.grading.source import from_cells, is_check_cell

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def _inputs(rng):
    return (rng.normal(size=3),)


def test_check_and_exercise_validate_their_arguments():
    with pytest.raises(ValueError, match="name must be an identifier; got 'a b'"):
        Check("a b", "f", 1, _inputs, np.abs)
    with pytest.raises(ValueError, match="points must be > 0; got 0"):
        Check("c", "f", 0, _inputs, np.abs)
    with pytest.raises(ValueError, match="cases must be >= 1; got 0"):
        Check("c", "f", 1, _inputs, np.abs, cases=0)
    with pytest.raises(ValueError, match="call must be a top-level def"):
        Check("c", "f", 1, _inputs, np.abs, call=lambda f, x: f(x))
    check_ = Check("c", "f", 1, _inputs, np.abs)
    with pytest.raises(ValueError, match="two digits like '01'; got '1'"):
        Exercise("1", "t", (check_,))
    with pytest.raises(ValueError, match="check names repeat"):
        Exercise("07", "t", (check_, check_))
    with pytest.raises(ValueError, match="exercise: expected one of .*'01'.*; got '99'"):
        get("99")


def test_allclose_explains_without_revealing_the_answer():
    compare = allclose()
    expected = np.array([0.25, 0.5])
    assert compare(np.array([0.25, 0.5]), expected) is None
    assert compare(np.zeros(3), expected) == "the output has shape (3,); expected shape (2,)"
    assert compare(np.zeros(2), expected) == "the output has the right shape but wrong values"
    assert compare("0.25", expected) == "the output should be numeric (got str)"
    assert compare(None, expected) == (
        "the output should be numeric (got None: does the function return it?)"
    )
    assert compare(np.array([np.nan, 0.5]), expected) == "the output contains NaN or inf"
    assert compare((1.0,), (1.0, 2.0)) == "the output should be a tuple of 2 values (got 1)"
    assert (
        compare({"w": np.ones(2)}, {"w": np.zeros(2)})
        == "the output['w'] has the right shape but wrong values"
    )


def test_inputs_depend_on_the_student_and_repeat_for_the_same_one():
    assert derive_seed("01", "alice") == derive_seed("01", "alice")
    assert derive_seed("01", "alice") != derive_seed("01", "bob")
    assert derive_seed("01", "alice") != derive_seed("02", "alice")
    for exercise in discover().values():
        for i, c in enumerate(exercise.checks):
            draws = [
                c.inputs(np.random.default_rng([derive_seed(exercise.id, s), i]))
                for s in ("alice", "bob")
            ]
            if draws == [(), ()]:  # an analysis question (exercise 41): nothing to vary
                continue
            flat = [
                np.concatenate(
                    [np.ravel(np.asarray(a, dtype=object)).astype(str) for a in _leaves(d)]
                )
                for d in draws
            ]
            assert flat[0].shape != flat[1].shape or (flat[0] != flat[1]).any(), (
                f"exercise {exercise.id} check {c.name}: inputs do not depend on the student"
            )


def _leaves(value):
    if isinstance(value, dict):
        return [leaf for v in value.values() for leaf in _leaves(v)]
    if isinstance(value, (tuple, list)):
        return [leaf for v in value for leaf in _leaves(v)]
    return [value]


def test_the_same_file_under_another_student_id_gets_other_inputs_same_score():
    path = os.path.join(ROOT, "solutions", "01_perceptrons.ipynb")
    alice, bob = grade(path, student_id="alice"), grade(path, student_id="bob")
    assert alice.seed != bob.seed and alice.score == bob.score == 10


def test_exercise_is_inferred_from_the_names_defined():
    assert infer("def perceptron_output(X, w, b):\n    pass\ndef xor(X): pass\n") == "01"
    assert infer("def sigmoid_prime(Z): pass\n") == "02"
    with pytest.raises(ValueError, match="cannot tell which exercise"):
        infer("def unrelated(): pass\n")


def test_check_cells_and_the_grader_call_are_skipped():
    cells = [
        {"cell_type": "code", "source": "import numpy as np"},
        {"cell_type": "code", "source": "def check_f():\n    assert False\n\ncheck_f()"},
        {"cell_type": "code", "source": "from tinyrl.grading import check\ncheck()"},
        {"cell_type": "code", "source": "%matplotlib inline\nx = 1"},
        {"cell_type": "markdown", "source": "text"},
    ]
    assert [is_check_cell(c) for c in cells[:4]] == [False, True, True, False]
    sub = from_cells(cells, "nb")
    assert "check_f" not in sub.source and "# %matplotlib inline" in sub.source
    # as Jupyter shows them: the 4th code cell (markdown not counted), or its execution count
    assert sub.where(sub.source.split("\n").index("x = 1") + 1) == "code cell 4, line 2"
    cells[3]["execution_count"] = 7
    sub = from_cells(cells, "nb")
    assert sub.where(sub.source.split("\n").index("x = 1") + 1) == "cell [7], line 2"


def test_local_check_prints_the_same_score(capsys):
    path = os.path.join(ROOT, "solutions", "02_backprop.ipynb")
    report = check(path)
    assert report.score == grade(path).score == 8
    assert "total                 8/8" in capsys.readouterr().out


def test_local_check_grades_the_cells_a_kernel_ran(monkeypatch, capsys):
    from tinyrl.grading import local

    history = [
        "",
        "import numpy as np",
        "def sigmoid(Z):\n    return 1 / (1 + np.exp(-Z))",
        "from tinyrl.grading import check\ncheck()",
    ]

    class Shell:
        user_ns = {"In": history}

    monkeypatch.delenv("JPY_SESSION_NAME", raising=False)
    monkeypatch.setattr(local, "_ipython", lambda: Shell())
    report = check()
    assert report.exercise == "02" and report.score == 1  # sigmoid only
    assert "Grading the cells this kernel ran, as exercise 02" in capsys.readouterr().out


def test_cli_errors(tmp_path, capsys):
    assert main(["grade", str(tmp_path / "missing.ipynb")]) == 2
    assert "no such file or folder" in capsys.readouterr().err
    assert main(["grade", str(tmp_path), "--jobs", "0"]) == 2
    assert "--jobs: expected an integer >= 1, got 0" in capsys.readouterr().err
    with pytest.raises(SystemExit, match="needs --tool"):
        main(["exercises", "export"])


def test_backprop_reference_passes_the_gradient_check():
    from tinyrl.grading.exercises.ex02_backprop import BACKPROP, network
    from tinyrl.nn import gradcheck

    for seed in range(3):
        X, Y, W1, b1, W2, b2 = BACKPROP.inputs(np.random.default_rng(seed))
        errors = gradcheck(network(W1, b1, W2, b2), X, Y, "quadratic")
        assert max(errors.values()) < 1e-7, errors


@pytest.mark.parametrize("exercise_id", sorted(discover()))
def test_every_mistake_differs_from_its_reference(exercise_id):
    """A mistake that raises, or equals the reference on all its check's inputs, can never
    be named."""
    exercise = get(exercise_id)
    for i, c in enumerate(exercise.checks):
        rng = np.random.default_rng([0, i])
        cases = [c.inputs(rng) for _ in range(c.cases)]
        for m in c.mistakes:
            differs = []
            for args in cases:
                try:
                    mistaken = c.run(m.impl, copy.deepcopy(args))
                except Exception:
                    continue
                expected = c.run(c.reference, copy.deepcopy(args))
                differs.append(c.compare(mistaken, expected) is not None)
            assert any(differs), (
                f"{c.name}: mistake {m.id} raises or gives the reference's answer on every case"
            )


def test_partial_credit_per_case(submit):
    code = (
        "_update, _calls = perceptron_update, []\n"
        "def perceptron_update(w, b, x, y, lr):\n"
        "    _calls.append(1)\n"
        "    w_new, b_new = _update(w, b, x, y, lr)\n"
        "    return (w_new, b_new) if len(_calls) <= 4 else (w, b)   # two cases of 2 samples\n"
    )
    report = grade(submit("partial", code))
    update = next(c for c in report.checks if c.name == "perceptron_update")
    assert (update.passed, update.cases, update.score, update.status) == (2, 4, 1.0, "partial")
    assert update.feedback.startswith("2 of 4 cases fail; first: ")
    assert "PARTIAL" in report.table()


def test_feedback_points_to_a_failing_helper(submit):
    report = grade(
        submit(
            "bad_nand",
            "def nand(X):\n    return 1 - perceptron_output(X, np.array([-2.0, -2.0]), 3.0)\n",
        )
    )
    xor = next(c for c in report.checks if c.name == "xor")
    summary = xor.feedback.split("\n")[0]  # then the failing case as code
    assert summary.endswith("It calls your nand, which fails its own check: fix that first.")
    nand = next(c for c in report.checks if c.name == "nand")
    assert "calls your" not in nand.feedback


def test_local_check_finds_the_saved_notebook_from_jupyters_session_name(monkeypatch, capsys):
    monkeypatch.chdir(os.path.join(ROOT, "exercises"))
    monkeypatch.setenv("JPY_SESSION_NAME", "some/server/root/exercises/01_perceptrons.ipynb")
    report = check()
    assert report.submission == "01_perceptrons.ipynb" and report.score == 0
    assert "Grading the saved file 01_perceptrons.ipynb" in capsys.readouterr().out
