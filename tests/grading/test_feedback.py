"""The grader's feedback (issue 19): a mistake is named only when it explains every failing
case, the same for every student; a changed argument fails its case and is named; a failing
case is code to paste, exact, by name, long arguments in a .npz; errors point at the graded
function in Jupyter's cell numbers; ``tinyrl grade`` user errors are one line, exit 2."""

import copy
import glob
import os
import pathlib
import re

import numpy as np
import pytest

from tinyrl.cli import main
from tinyrl.grading import present, source
from tinyrl.grading.exercises import discover, get
from tinyrl.grading.feedback import case_failure, changed_arguments, diagnose
from tinyrl.grading.grader import derive_seed, draw_cases, grade, score_check
from tinyrl.grading.sandbox import CallStatus, Outcome
from tinyrl.grading.spec import MUTATES_INPUT, Check, Mistake

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MUTANTS = os.path.join(ROOT, "tests", "grading", "mutants")
HEADER = re.compile(r"^# expect: fails=(\S+) mistake=(\S+)", re.MULTILINE)
STUDENTS = ("ada", "grace")  # two are enough to see a label that depends on the student


def _solution_source(exercise_id):
    (path,) = glob.glob(os.path.join(ROOT, "solutions", f"{exercise_id}_*.ipynb"))
    return source.load(path).source


def _in_process(namespace, check, seed, index):
    """Grade one check on the functions of ``namespace`` in this process (trusted code
    only: the mutants), as the grader scores the sandbox's outcomes."""
    cases, expected, allowed = draw_cases(check, seed, index)
    outcomes = []
    for args in cases:
        mine = copy.deepcopy(args)
        try:
            with np.errstate(all="ignore"):
                output = check.run(namespace[check.function], mine)
        except Exception as exc:
            outcomes.append(Outcome(CallStatus.ERROR, type=type(exc).__name__, message=str(exc)))
            continue
        outcomes.append(Outcome(CallStatus.OK, output=output, args_after=mine))
    sub = source.Submission("in-process", "")
    with np.errstate(all="ignore"):
        return score_check(check, outcomes, cases, expected, sub, allowed)


def _mutants(prefixes=("01", "02", "03", "10")):
    paths = []
    for prefix in prefixes:
        paths += sorted(glob.glob(os.path.join(MUTANTS, f"{prefix}_*.py")))
    return [pytest.param(p, id=os.path.basename(p)[:-3]) for p in paths]


@pytest.mark.parametrize("path", _mutants())
def test_a_mutant_loses_the_same_checks_with_the_same_label_for_every_student(path):
    code = pathlib.Path(path).read_text()
    fails, mistake = HEADER.search(code).groups()
    exercise = get(os.path.basename(path)[:2])
    namespace = {"__name__": "submission"}
    exec(compile(_solution_source(exercise.id) + "\n" + code, path, "exec"), namespace)
    labels = set()
    for student in STUDENTS:
        seed = derive_seed(exercise.id, student)
        results = [_in_process(namespace, c, seed, i) for i, c in enumerate(exercise.checks)]
        lost = {r.name for r in results if r.score < r.points}
        assert lost == set(fails.split(",")), (student, lost)
        named = {r.name: r.mistake for r in results if r.name in lost}
        assert mistake in named.values(), (student, named)
        # where a check of the mutant's own function fails, the label is the mutant's
        labels.add(tuple(sorted((k, v) for k, v in named.items() if v is not None)))
    assert len(labels) == 1, f"the labels depend on the student: {labels}"


def _check(mistakes, cases=3):
    return Check(
        "f",
        "f",
        1,
        lambda rng: (rng.normal(size=3),),
        lambda x: 2 * x,
        cases=cases,
        mistakes=mistakes,
    )


def _failures(check, outputs, cases):
    out = []
    for output, args in zip(outputs, cases):
        outcome = Outcome(CallStatus.OK, output=output, args_after=copy.deepcopy(args))
        failure = case_failure(check, outcome, args, check.reference(*args), None)
        out.append((failure, outcome, args))
    return out


def test_a_mistake_that_explains_only_some_failing_cases_is_not_named():
    check = _check((Mistake("triple", "x3", lambda x: 3 * x),))
    cases = [(np.array([1.0, 2.0, 3.0]) + i,) for i in range(3)]
    outputs = [3 * cases[0][0], 3 * cases[1][0], -cases[2][0]]  # the last one: something else
    assert diagnose(check, _failures(check, outputs, cases)) is None
    outputs[2] = 3 * cases[2][0]
    assert diagnose(check, _failures(check, outputs, cases)).id == "triple"


def test_a_case_that_raised_leaves_the_mistake_unnamed():
    check = _check((Mistake("triple", "x3", lambda x: 3 * x),))
    args = (np.ones(3),)
    failures = _failures(check, [3 * args[0]], [args])
    error = Outcome(CallStatus.ERROR, type="ValueError", message="no")
    failures.append(
        (case_failure(check, error, args, 2 * args[0], source.Submission("s", "")), error, args)
    )
    assert diagnose(check, failures) is None


def test_a_changed_argument_fails_the_case_and_is_named():
    check = _check(())
    x = np.array([1.0, 2.0, 3.0])
    changed = x.copy()
    changed[0] = 0.0
    outcome = Outcome(CallStatus.OK, output=2 * x, args_after=(changed,))
    failure = case_failure(check, outcome, (x,), 2 * x, None)
    assert failure.kind == "changed" and "f changed its argument x" in failure.text
    mistake = diagnose(check, [(failure, outcome, (x,))])
    assert mistake.id == MUTATES_INPUT
    # unreadable after the call (None), or another type: changed too
    assert changed_arguments(check, (x,), None) == ["x"]
    assert changed_arguments(check, (x,), ([1.0, 2.0, 3.0],)) == ["x"]
    assert changed_arguments(check, (x,), (x.copy(),)) == []
    # an argument the function is meant to change, or that the reference changes, may change
    assert changed_arguments(check, (x,), (changed,), allowed=("x",)) == []


@pytest.mark.parametrize("exercise_id", sorted(discover()))
def test_every_check_names_its_arguments_as_the_solution_does(exercise_id):
    """The names the mutation check and the failing case use are the solution's own."""
    namespace = {"__name__": "solution"}
    exec(compile(_solution_source(exercise_id), "solution", "exec"), namespace)
    import inspect

    rng = np.random.default_rng(0)
    for check in get(exercise_id).checks:
        names = check.argument_names()
        assert len(names) == len(check.inputs(rng)), check.name
        assert set(check.mutable) <= set(names), check.name
        if check.call is None and check.present is None:
            student = list(inspect.signature(namespace[check.function]).parameters)
            assert list(names) == student[: len(names)], (check.name, names, student)


def test_a_case_is_exact_python_and_long_arguments_go_to_an_npz(tmp_path):
    rng = np.random.default_rng(3)
    values = {
        "X": rng.normal(size=(6, 5)),
        "b": 0.1 + 0.2,
        "n": np.arange(3),
        "params": {"W": rng.normal(size=(4, 4)), "b": np.zeros(2)},
        "flag": True,
    }
    inline = present.case_code(values, "f(X, b, n, params, flag)")
    assert "case = np.load" not in inline and "# shape (6, 5)" in inline
    path = tmp_path / "sub_f_case.npz"
    saved = present.case_code(values, "f(X, b, n, params, flag)", str(path))
    assert path.exists() and saved.splitlines()[0].startswith('case = np.load("sub_f_case.npz")')
    assert "b = 0.30000000000000004" in saved and "n = np.array([0, 1, 2])" in saved
    for code in (inline, saved):
        namespace = {"np": np, "f": lambda *a: a}
        cwd = os.getcwd()
        os.chdir(tmp_path)
        try:
            exec(code.rsplit("\n", 1)[0], namespace)
        finally:
            os.chdir(cwd)
        assert np.array_equal(namespace["X"], values["X"])  # bit for bit
        assert np.array_equal(namespace["params"]["W"], values["params"]["W"])
        assert namespace["b"] == values["b"] and namespace["flag"] is True
    assert eval(present.literal(np.array([1.0, 2.0])))[0].dtype == np.float64
    assert present.literal(np.array([np.inf])) is None  # not valid Python: saved, or repr


def test_feedback_shows_the_case_by_name_and_the_graded_functions_frame(submit, tmp_path):
    # xor fails inside nand: the error points at xor's line, then says where inside nand
    code = (
        "def nand(X):\n"
        "    if X.shape[0] > 2:\n"
        "        raise ValueError('boom')\n"
        "    return perceptron_output(X, np.array([-2.0, -2.0]), 3.0)\n"
    )
    report = grade(submit("located", code, base=True), cases_dir=str(tmp_path))
    xor = next(c for c in report.checks if c.name == "xor")
    assert re.search(r"in xor at line \d+, inside nand at line \d+", xor.feedback), xor.feedback
    summary, *case = xor.feedback.split("\n")
    assert case[0] == "The first failing case, to paste into a cell:"
    assert case[-1] == "    xor(X)" and case[1].startswith("    X = np.array([[")
    assert "It looks like" not in summary  # an error explains no mistake
    table = report.table()
    assert "\n    xor(X)\n" in table


def test_a_notebook_error_is_located_by_the_cell_numbers_jupyter_shows(tmp_path):
    from tinyrl.grading.source import read_notebook

    path = os.path.join(ROOT, "solutions", "01_perceptrons.ipynb")
    notebook = read_notebook(path)
    code_cells = [c for c in notebook["cells"] if c["cell_type"] == "code"]
    for n, cell in enumerate(code_cells, start=1):
        cell["execution_count"] = n + 10
    target = next(c for c in code_cells if "def nand" in "".join(c["source"]))
    target["source"] = "def nand(X):\n    raise ValueError('boom')\n"
    import json

    out = tmp_path / "01_perceptrons.ipynb"
    out.write_text(json.dumps(notebook))
    report = grade(str(out))
    nand = next(c for c in report.checks if c.name == "nand")
    count = target["execution_count"]
    assert f"nand raised ValueError: boom (in nand at cell [{count}], line 2)" in nand.feedback


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["solutions/01_perceptrons.ipynb", "--exercise", "99"], "--exercise: expected one of"),
        (["solutions", "--exercise", "x1"], "--exercise: expected one of"),
        (["notebooks/01_perceptrons.ipynb"], "is not an exercise"),
        (["README.md"], "must be a .ipynb or .py file"),
        (["solutions", "--jobs", "0"], "--jobs: expected an integer >= 1, got 0"),
        (["solutions", "--timeout", "-1"], "--timeout: expected seconds > 0, got -1.0"),
        (["solutions", "--budget", "nan"], "--budget: expected seconds > 0, got nan"),
    ],
)
def test_grade_user_errors_are_one_line_and_exit_2(argv, message, capsys, monkeypatch):
    monkeypatch.chdir(ROOT)
    assert main(["grade", *argv]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and message in err, err


def _add_one_in_place(x):
    x += 1.0
    return x


def test_an_argument_the_reference_changes_may_change():
    check = Check("g", "g", 1, lambda rng: (np.zeros(2),), _add_one_in_place, cases=1)
    _, _, allowed = draw_cases(check, seed=1, index=0)
    assert allowed == [["x"]]


def test_a_check_presents_its_case_in_the_students_terms():
    check = Check(
        "net",
        "train_step",
        1,
        lambda rng: ("online", (4, 2), 7),
        lambda kind, sizes, seed: 0.0,
        present=lambda kind, sizes, seed: {"W": np.zeros(sizes), "lr": 0.5},
        template="train_step(W, lr)",
    )
    values, call = check.shown(("online", (4, 2), 7))
    assert list(values) == ["W", "lr"] and call == "train_step(W, lr)"
    assert check.argument_names() == ("kind", "sizes", "seed")  # what the mutation check uses
