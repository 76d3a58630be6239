"""The grader's hardening, piece by piece: secret-salted seeds, safe output, the structural
check-cell rule, comparisons that never raise, the allowed modules, copy detection."""

import json
import os
import shutil

import numpy as np
import pytest

from tinyrl.cli import main
from tinyrl.grading import Exercise, grade, isolation, source
from tinyrl.grading.exercises import discover, get
from tinyrl.grading.grader import derive_seed, resolve_secret
from tinyrl.grading.report import csv_summary, safe, table
from tinyrl.grading.similarity import similar, similarity_report
from tinyrl.grading.spec import allclose

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SOLUTION_01 = os.path.join(ROOT, "solutions", "01_perceptrons.ipynb")


# -- secrets ----------------------------------------------------------------------------------
def test_the_secret_salts_the_seed_and_is_found_in_order(tmp_path, monkeypatch):
    plain = derive_seed("01", "alice")
    assert derive_seed("01", "alice", "k1") not in (plain, derive_seed("01", "alice", "k2"))
    assert derive_seed("01", "alice", "k1") == derive_seed("01", "alice", "k1")
    secret_file = tmp_path / "secret.txt"
    secret_file.write_text("from-file\nignored\n")
    monkeypatch.setenv("TINYRL_GRADING_SECRET", "from-env")
    assert resolve_secret("given", str(secret_file)) == "given"
    assert resolve_secret(None, str(secret_file)) == "from-file"
    assert resolve_secret() == "from-env"
    monkeypatch.delenv("TINYRL_GRADING_SECRET")
    assert resolve_secret() is None
    (tmp_path / "empty").write_text("\n")
    with pytest.raises(ValueError, match="secret_file: expected a secret"):
        resolve_secret(None, str(tmp_path / "empty"))


def test_without_a_secret_the_table_warns_and_no_seed_is_printed(capsys, monkeypatch):
    monkeypatch.delenv("TINYRL_GRADING_SECRET", raising=False)
    assert main(["grade", SOLUTION_01]) == 0
    out = capsys.readouterr().out
    assert "WARNING: no instructor secret (--secret)" in out and "seed" not in out
    assert main(["grade", SOLUTION_01, "--secret", "k"]) == 0
    out = capsys.readouterr().out
    assert "no instructor secret" not in out and "total                          10/10" in out


# -- output that a submission controls -------------------------------------------------------
def test_safe_text_is_one_printable_line():
    assert safe("a\nb\r\x1b[31m\ud800é") == "a\\nb\\r\\x1b[31m\\ud800é"
    safe("\ud800").encode("ascii", "backslashreplace")  # encodable anywhere


def test_csv_cells_never_start_a_formula(tmp_path):
    from tinyrl.grading.grader import Report

    report = Report("01", "t", "=cmd|' /C calc'!A0.py", "+1", 0, import_error="@SUM(1)\nx")
    text = csv_summary([report])
    row = text.splitlines()[1]
    assert row.startswith("'=cmd") and ",'+1," in row and "'@SUM(1)\\nx" in row
    assert "\n" not in table(report).split("Your code did not run: ")[1].split("\ncheck")[0]


# -- which cells are graded ---------------------------------------------------------------------
@pytest.mark.parametrize(
    "code, skipped",
    [
        ("def check_xor():\n    assert xor(1)\n\ncheck_xor()\n", True),
        ("from tinyrl.grading import check\ncheck()\n", True),
        ("import tinyrl.grading\ntinyrl.grading.check()\n", True),
        ("# I check (by hand) that z = 0 gives 0\ndef f(z):\n    return z\n", False),
        ("def f():\n    '''uses tinyrl.grading.check (z)'''\n    return 1\n", False),
        ("def check_xor():\n    pass\n\ndef xor(X):\n    return X\n", False),
        ("x = (", False),  # a syntax error is graded, so the student sees it
        ("", False),
    ],
)
def test_check_cells_are_recognised_by_structure_not_text(code, skipped):
    assert source.is_check_cell({"cell_type": "code", "source": code, "metadata": {}}) is skipped


def test_an_honest_comment_mentioning_check_costs_nothing(tmp_path):
    notebook = source.read_notebook(SOLUTION_01)
    for cell in notebook["cells"]:
        if "BEGIN SOLUTION" in source.cell_source(cell):
            cell["source"] = "# I check (by hand) that z = 0 gives 0, see tinyrl.grading\n" + (
                source.cell_source(cell)
            )
            cell["metadata"]["tags"] = []
    path = tmp_path / "honest.ipynb"
    path.write_text(json.dumps(notebook))
    assert grade(str(path)).score == 10


def test_a_ragged_output_costs_only_its_case():
    compare = allclose()
    assert "not an array of numbers" in compare([[1.0], [2.0, 3.0]], np.zeros((2, 2)))
    assert compare(object(), np.zeros(2)) is not None


def test_a_notebook_that_is_not_one_is_a_row_of_its_own(tmp_path, capsys):
    cells = {
        "number": {"cells": [{"cell_type": "code", "source": 5, "metadata": {}}]},
        "list_of_ints": {"cells": [{"cell_type": "code", "source": [1, 2], "metadata": {}}]},
        "metadata_list": {"cells": [{"cell_type": "code", "source": "", "metadata": []}]},
    }
    for name, notebook in cells.items():
        (tmp_path / f"{name}.ipynb").write_text(json.dumps(notebook))
    shutil.copy(SOLUTION_01, tmp_path / "zz_good.ipynb")
    csv_path = tmp_path / "out.csv"
    assert main(["grade", str(tmp_path), "--exercise", "01", "--csv", str(csv_path)]) == 0
    lines = csv_path.read_text().splitlines()
    assert len(lines) == 5 and lines[-1].split(",")[4] == "10"


# -- what the child may import ----------------------------------------------------------------
def test_allowed_modules_never_include_the_grader_or_a_reference():
    for exercise in discover().values():
        allowed = isolation.allowed_modules(exercise)
        view = isolation.view_files(allowed)
        assert not any("/grading/" in inside for inside in view), exercise.id
        refs = [r for r in exercise.references if not any(r.startswith(a) for a in allowed)]
        for ref in refs:
            solvers = [p for p in view.values() if p.endswith(os.path.join(*ref.split(".")[1:]))]
            assert not solvers, (exercise.id, ref)
    assert isolation.default_allowed(("tinyrl.nn",)) == (
        "tinyrl._checks",
        "tinyrl.data",
        "tinyrl.envs",
        "tinyrl.mdp",
        "tinyrl.plot",
    )


def test_exercise_allowed_is_checked():
    check = get("01").checks[0]
    with pytest.raises(ValueError, match="allowed: expected a tuple of tinyrl module names"):
        Exercise("98", "t", (check,), allowed="tinyrl.envs")
    assert Exercise("98", "t", (check,)).allowed is None  # the default: computed


# -- copy detection --------------------------------------------------------------------------
XOR_A = """
def xor(X):
    '''XOR from NAND gates.'''
    a, b = X[:, 0], X[:, 1]
    middle = nand(np.stack([a, b], axis=1))
    left = nand(np.stack([a, middle], axis=1))
    right = nand(np.stack([b, middle], axis=1))
    return nand(np.stack([left, right], axis=1))
"""
XOR_RENAMED = """
def xor(X):
    p,q=X[:,0],X[:,1]   # same code, other names, other constants and spacing
    m=nand(np.stack([p,q],axis=2))
    l=nand(np.stack([p,m],axis=2))
    r=nand(np.stack([q,m],axis=2))
    return nand(np.stack([l,r],axis=2))
"""
XOR_OTHER = """
def xor(X):
    X = np.asarray(X, dtype=int)
    out = np.zeros(len(X), dtype=int)
    for i in range(len(X)):
        if X[i, 0] != X[i, 1]:
            out[i] = 1
        else:
            out[i] = 0
    return out
"""
XOR_TINYRL = """
def xor(bits):
    bits = np.asarray(bits)
    x, y = bits[:, 0], bits[:, 1]
    z = _nand(x, y)
    return _nand(_nand(x, z), _nand(y, z))
"""


def test_similarity_flags_copies_and_tinyrls_code_and_changes_no_score(tmp_path, capsys):
    base = "# tinyrl-exercise: 01\nimport numpy as np\n"
    for name, code in [("alice", XOR_A), ("bob", XOR_RENAMED), ("carol", XOR_OTHER)]:
        (tmp_path / f"{name}.py").write_text(base + code)
    (tmp_path / "dave.py").write_text(base + XOR_TINYRL)
    paths = sorted(str(p) for p in tmp_path.glob("*.py"))
    pairs = {(m.a, m.b, m.function) for m in similar(paths)}
    assert ("alice.py", "bob.py", "xor") in pairs
    assert ("dave.py", "tinyrl", "xor") in pairs
    assert not any("carol.py" in (a, b) for a, b, _ in pairs)
    text = similarity_report(str(tmp_path))
    assert "alice.py: xor matches bob.py's xor (100%)" in text
    assert "dave.py: xor matches tinyrl's perceptron.py:xor_circuit" in text
    csv_path = tmp_path / "with.csv"
    assert main(["grade", str(tmp_path), "--similarity", "--csv", str(csv_path)]) == 0
    assert "Similarity (4 submissions" in capsys.readouterr().out
    without = tmp_path / "without.csv"
    assert main(["grade", str(tmp_path), "--csv", str(without)]) == 0
    assert csv_path.read_text() == without.read_text()
