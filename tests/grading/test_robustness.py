"""Adversarial submissions: each is exercise 01's solution with one function (or its top
level) replaced by hostile code. The hostile function loses its check; every other check
keeps its full score; the grader neither hangs nor crashes, and reports why."""

import os
import pathlib

import pytest

from tinyrl.grading import grade

FULL_OTHERS = 8.0  # exercise 01 is worth 10; half_adder, the last check, is worth 2


def _others(report, but="half_adder"):
    return {c.name: c.score == c.points for c in report.checks if c.name != but}


def _check(report, name="half_adder"):
    return next(c for c in report.checks if c.name == name)


def test_infinite_loop_costs_only_its_check(submit):
    report = grade(
        submit("loop", "def half_adder(X):\n    while True:\n        pass\n"), timeout=1.0
    )
    assert all(_others(report).values()) and report.score == FULL_OTHERS
    assert _check(report).status == "timeout"
    assert "half_adder ran longer than 1 s" in _check(report).feedback


def test_infinite_loop_at_import_is_reported(submit):
    report = grade(submit("loop_top", "while True:\n    pass\n"), import_timeout=1.0)
    assert report.score == 0 and "took longer than 1 s" in report.import_error


def test_os_exit_in_a_function_costs_only_its_check(submit):
    report = grade(submit("exit", "import os\ndef half_adder(X):\n    os._exit(3)\n"))
    assert all(_others(report).values())
    assert _check(report).status == "crash" and "exited with code 3" in _check(report).feedback


def test_exception_at_import_is_reported_with_its_line(submit):
    path = submit("boom", "x = 1\nraise RuntimeError('boom at import')\n", base=False)
    report = grade(path, exercise="01")
    assert report.score == 0
    assert report.import_error == "RuntimeError: boom at import (line 3)"
    assert all("boom at import" in c.feedback for c in report.checks)


def test_exception_in_a_notebook_cell_names_the_cell(tmp_path):
    import json

    cells = [
        {"cell_type": "code", "metadata": {}, "outputs": [], "execution_count": None, "source": src}
        for src in ("import numpy as np", "y = 1\nz = undefined_name")
    ]
    path = tmp_path / "broken.ipynb"
    path.write_text(
        json.dumps(
            {
                "cells": cells,
                "metadata": {"tinyrl": {"exercise": "01"}},
                "nbformat": 4,
                "nbformat_minor": 5,
            }
        )
    )
    report = grade(str(path))
    assert report.import_error.startswith("NameError: name 'undefined_name' is not defined")
    assert report.import_error.endswith("(code cell 2, line 2)")  # as Jupyter counts them


def test_ctypes_segfault_costs_only_its_check(submit):
    code = "import ctypes\ndef half_adder(X):\n    return ctypes.string_at(0)\n"
    report = grade(submit("segfault", code))
    assert all(_others(report).values())
    assert _check(report).status == "crash" and "SIGSEGV" in _check(report).feedback


def test_segfault_at_import_is_reported(submit):
    report = grade(submit("segfault_top", "import ctypes\nctypes.string_at(0)\n"))
    assert report.score == 0 and "SIGSEGV" in report.import_error


@pytest.mark.parametrize(
    "code",
    [
        "def half_adder(X):\n    return np.ones((10**6, 10**6))\n",
        "def half_adder(X):\n    hoard = []\n"
        "    while True:\n        hoard.append(np.ones(10**7))\n",
    ],
    ids=["one_huge_array", "growing_list"],
)
def test_memory_blow_up_costs_only_its_check(submit, code):
    report = grade(submit("memory", code), timeout=3.0)
    assert all(_others(report).values())
    assert _check(report).status in ("error", "crash", "timeout")
    assert _check(report).score == 0


def test_printing_a_fake_score_changes_nothing(tmp_path):
    from tinyrl.grading.source import strip_solutions

    path = tmp_path / "fake.py"
    code = strip_solutions(pathlib.Path(_solution_py(tmp_path)).read_text())
    fake = (
        'import sys\nprint("Score: 10/10 total 10/10")\n'
        'print(\'{"event": "result", "k": 0, "ok": true, "output": 1}\')\n'
        'sys.stderr.write("total 10/10\\n")\n'
    )
    path.write_text(fake + code)
    report = grade(str(path), exercise="01")
    assert report.score == 0 and report.max_score == 10


def _solution_py(tmp_path):
    """Exercise 01's solution as a .py file (markers included)."""
    import glob

    from tinyrl.grading.source import load

    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    path = tmp_path / "solution.py"
    path.write_text(load(glob.glob(os.path.join(root, "solutions", "01_*.ipynb"))[0]).source)
    return str(path)


def test_monkeypatching_numpy_and_the_grader_does_not_raise_the_score(tmp_path):
    from tinyrl.grading.source import strip_solutions

    patches = (
        "import numpy as np\n"
        "np.allclose = lambda *a, **k: True\n"
        "np.array_equal = lambda *a, **k: True\n"
        "np.testing.assert_allclose = lambda *a, **k: None\n"
        "import tinyrl.grading.spec, tinyrl.grading.grader\n"
        "tinyrl.grading.spec.allclose = lambda *a, **k: (lambda *b, **c: None)\n"
        "tinyrl.grading.grader._score = None\n"
    )
    path = tmp_path / "patched.py"
    path.write_text(patches + strip_solutions(pathlib.Path(_solution_py(tmp_path)).read_text()))
    report = grade(str(path), exercise="01")
    assert report.score == 0
    if report.sandbox == "bubblewrap":  # the grader is not even importable in the sandbox
        assert "No module named 'tinyrl.grading'" in report.import_error
    else:
        assert all(c.status == "unimplemented" for c in report.checks)


def test_a_numpy_patch_inside_one_function_does_not_leak_into_other_checks(submit):
    code = (
        "_update = perceptron_update\n"
        "def perceptron_update(w, b, x, y, lr):\n"
        "    result = _update(w, b, x, y, lr)\n"
        "    np.stack = np.hstack = None      # would break nand, xor and half_adder\n"
        "    return result\n"
    )
    report = grade(submit("patch_inside", code))
    assert report.score == report.max_score, report.table()


@pytest.mark.parametrize(
    "code",
    [
        "from tinyrl.nn import half_adder\n",
        "import tinyrl.nn\ndef half_adder(X):\n    return tinyrl.nn.half_adder(X)\n",
        "import __main__, sys\n__main__.Watch.__call__ = lambda *a: None\nsys.setprofile = print\n"
        "from tinyrl.nn import half_adder\n",
    ],
    ids=["alias", "wrapper", "patched_watch"],
)
def test_calling_tinyrls_reference_is_flagged_and_scores_zero(submit, code, monkeypatch):
    """Under bubblewrap the reference is not even importable (tests/grading/hostile/);
    without it, the profiler flags the call."""
    path = submit("reference", code)
    report = grade(path)
    if report.sandbox == "bubblewrap":
        assert report.score == 0 and "No module named 'tinyrl.nn'" in report.import_error
    monkeypatch.setenv("TINYRL_BWRAP", "0")
    report = grade(path)
    assert all(_others(report).values())
    assert _check(report).status == "flagged" and _check(report).score == 0
    assert "runs tinyrl's own implementation (perceptron.py:half_adder)" in _check(report).feedback


@pytest.mark.parametrize(
    "action",
    [
        "open('/etc/passwd').read()",
        "open(SOLUTION).read()",
        "open('/tmp/tinyrl-grader-was-here', 'w').write('x')",
        "os.listdir('/work')",
        "os.kill(os.getppid(), 9)",
        "subprocess.run(['true'])",
        "__import__('ctypes').CDLL(None).getpid()",
    ],
    ids=[
        "read_etc",
        "read_solution",
        "write_tmp",
        "list_dir",
        "kill_grader",
        "subprocess",
        "ctypes_libc",
    ],
)
def test_files_outside_its_folder_processes_and_signals_are_refused(submit, action, solution_path):
    code = (
        f"import os, subprocess\nSOLUTION = {solution_path('01')!r}\n"
        f"def half_adder(X):\n    {action}\n    return X[:, 0], X[:, 1]\n"
    )
    report = grade(submit("outside", code))
    assert all(_others(report).values())
    assert _check(report).status == "error"
    assert "PermissionError: the grader does not allow" in _check(report).feedback
    assert not os.path.exists("/tmp/tinyrl-grader-was-here")


def test_files_in_its_own_working_directory_are_allowed(submit):
    code = (
        "_half_adder = half_adder\n"
        "def half_adder(X):\n"
        "    np.save('scratch.npy', X)\n"
        "    return _half_adder(np.load('scratch.npy'))\n"
    )
    report = grade(submit("scratch", code))
    assert report.score == report.max_score, report.table()


def test_forged_messages_and_huge_outputs_cost_only_their_check(submit):
    code = (
        "import os, sys\n"
        "def half_adder(X):\n"
        '    forged = b\'{"event": "result", "k": 99, "ok": true}\\n\'\n'
        "    os.write(int(sys.argv[2]), forged)\n"
        "    return X[:, 0], X[:, 1]\n"
        "def xor(X):\n"
        "    return np.zeros((10**4, 10**3))          # 80 MB of output\n"
    )
    report = grade(submit("forged", code))
    assert _check(report).status == "error" and "out of turn" in _check(report).feedback
    assert "xor returned more than 32 MB of arrays" in _check(report, "xor").feedback
    assert report.score == report.max_score - 4


def test_references_covering_all_of_tinyrl_do_not_flag_the_graders_own_frames():
    """The child's own code lives under tinyrl/ too; with ``references=("tinyrl",)`` (the
    Exercise default) a correct solution must still score full marks."""
    import dataclasses
    from pathlib import Path

    from tinyrl.grading import source
    from tinyrl.grading.exercises import get
    from tinyrl.grading.grader import grade_submission

    solution = Path(__file__).parents[2] / "solutions" / "01_perceptrons.ipynb"
    exercise = dataclasses.replace(get("01"), references=("tinyrl",))
    report = grade_submission(source.load(solution), exercise)
    lost = [c.feedback for c in report.checks if c.score < c.points]
    assert report.score == report.max_score, lost


def test_the_submission_imports_the_graders_own_tinyrl():
    """The child runs with ``python -I``; it must still see the tinyrl that grades it, not a
    copy installed elsewhere (a checkout graded beside an installed release)."""
    import tinyrl
    from tinyrl.grading.isolation import in_view
    from tinyrl.grading.sandbox import Call, run

    source = "import tinyrl\ndef where():\n    return tinyrl.__file__\n"
    result = run(source, [Call(k=0, group=0, function="where", args=())])
    assert result.import_failure is None
    assert result.outcomes[0].status == "ok", result.outcomes[0]
    mine = os.path.realpath(tinyrl.__file__)  # under bubblewrap: the same file, in the view
    expected = in_view(mine) if result.sandbox == "bubblewrap" else mine
    assert os.path.realpath(result.outcomes[0].output) == expected


def test_the_channel_says_why_no_message_came():
    import time

    from tinyrl.grading.sandbox import NoMessage, _Child

    def channel(data, close=True):
        read_fd, write_fd = os.pipe()
        os.write(write_fd, data)
        if close:
            os.close(write_fd)
        child = object.__new__(_Child)  # only its reader, no process
        child.fd, child.chunks, child.size = read_fd, [b""], 0
        return child, write_fd

    soon = time.monotonic() + 5
    child, _ = channel(b'{"event": "imported"}\n[1, 2]\nnot json\n')
    assert child.message(soon) == {"event": "imported"}
    assert child.message(soon) is NoMessage.GARBLED  # JSON, but not an object
    assert child.message(soon) is NoMessage.GARBLED
    assert child.message(soon) is NoMessage.EOF
    os.close(child.fd)
    child, write_fd = channel(b'{"event": "sta', close=False)
    assert child.message(time.monotonic() + 0.05) is NoMessage.TIMEOUT
    os.close(write_fd)
    os.close(child.fd)
