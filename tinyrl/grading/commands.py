"""What ``tinyrl grade`` and ``tinyrl exercises`` do (``tinyrl/cli.py`` only parses)."""

from __future__ import annotations

import json
import os
import sys
import time

from tinyrl.grading import pipeline
from tinyrl.grading.batch import grade_folder, grade_one
from tinyrl.grading.grader import BUDGET, resolve_secret
from tinyrl.grading.report import csv_summary, gradescope, safe, table
from tinyrl.grading.sandbox import SandboxMissing


def _print(text, file=None, end="\n"):
    """Print whatever the terminal's encoding, never raising on a character."""
    file = file or sys.stdout
    encoding = getattr(file, "encoding", None) or "utf-8"
    file.write((text + end).encode(encoding, "backslashreplace").decode(encoding, "replace"))


def grade_command(
    path,
    *,
    exercise=None,
    timeout=None,
    gradescope_path=None,
    csv_path=None,
    jobs=1,
    student_id=None,
    secret=None,
    secret_file=None,
    budget=BUDGET,
    require_sandbox=False,
    similarity=False,
) -> int:
    """Grade a notebook, a ``.py`` file or a folder; print tables; write JSON/CSV if asked.

    Returns the exit code: 0 when every submission was graded (whatever its score), 2 on a
    user error, said in one line: ``jobs``, ``timeout`` or ``budget`` out of range, ``path``
    does not exist, ``exercise`` is no exercise's id,
    the one file given is no exercise (a lecture notebook, a README) or cannot be read, or
    the secret file cannot be read; 3 when ``require_sandbox`` is asked and bubblewrap
    cannot run. In a folder, a file that cannot be graded gets its own row instead.
    """
    if not os.path.exists(path):
        _print(f"tinyrl grade: no such file or folder: {safe(path)}", file=sys.stderr)
        return 2
    problem = _bad_option(jobs, timeout, budget) or _not_gradable(path, exercise)
    if problem:
        _print(f"tinyrl grade: {safe(problem)}", file=sys.stderr)
        return 2
    try:
        secret = resolve_secret(secret, secret_file)
    except (OSError, ValueError) as exc:
        _print(f"tinyrl grade: {safe(exc)}", file=sys.stderr)
        return 2
    options = {"secret": secret, "budget": budget, "require_sandbox": require_sandbox}
    root = os.environ.get("AUTOGRADER_ROOT", "/autograder")
    metadata = os.path.join(root, "submission_metadata.json")
    if student_id is None and not os.path.isdir(path) and os.path.isfile(metadata):
        from tinyrl.grading.gradescope import submitter_id

        try:  # on Gradescope: the submitter, not the file name every student shares
            with open(metadata, encoding="utf-8") as f:
                student_id = submitter_id(json.load(f))
        except (OSError, ValueError):
            pass
    start = time.monotonic()
    try:
        if os.path.isdir(path):
            reports = grade_folder(path, exercise=exercise, timeout=timeout, jobs=jobs, **options)
        else:
            folder = os.path.dirname(os.path.abspath(path))  # a failing case's .npz, beside it
            reports = [
                grade_one(
                    path,
                    exercise=exercise,
                    student_id=student_id,
                    timeout=timeout,
                    cases_dir=folder if os.access(folder, os.W_OK) else None,
                    **options,
                )
            ]
    except SandboxMissing as exc:
        _print(f"tinyrl grade: {exc}; nothing was graded", file=sys.stderr)
        return 3
    elapsed = time.monotonic() - start
    for report in reports:
        try:
            _print(table(report), end="\n\n")
        except Exception as exc:  # a report that cannot be shown must not stop the others
            _print(f"{safe(report.submission)}: the report could not be printed ({safe(exc)})")
    if similarity and len(reports) > 1:
        from tinyrl.grading.similarity import similarity_report

        _print(similarity_report(path if os.path.isdir(path) else [path]), end="\n\n")
    if len(reports) > 1:
        print(f"{len(reports)} submissions graded in {elapsed:.1f} s")
    if gradescope_path:
        if os.path.isdir(path):
            os.makedirs(gradescope_path, exist_ok=True)
            targets = [
                os.path.join(gradescope_path, os.path.splitext(r.submission)[0] + ".json")
                for r in reports
            ]
        else:
            targets = [gradescope_path]
        for report, target in zip(reports, targets):
            with open(target, "w", encoding="utf-8") as f:
                json.dump(gradescope(report, execution_time=elapsed / len(reports)), f, indent=1)
    if csv_path:
        with open(csv_path, "w", encoding="utf-8", newline="") as f:
            f.write(csv_summary(reports))
    return 0


def _bad_option(jobs, timeout, budget) -> str | None:
    """What is wrong with ``--jobs``, ``--timeout`` or ``--budget``, or None."""
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        return f"--jobs: expected an integer >= 1, got {jobs!r}"
    for name, value in (("--timeout", timeout), ("--budget", budget)):
        if value is not None and not value > 0:  # NaN too
            return f"{name}: expected seconds > 0, got {value!r}"
    return None


def _not_gradable(path, exercise) -> str | None:
    """Why ``tinyrl grade path --exercise exercise`` cannot grade anything, or None."""
    from tinyrl.grading import source
    from tinyrl.grading.exercises import discover, infer

    known = discover()
    if exercise is not None:
        key = f"{int(exercise):02d}" if str(exercise).isdigit() else str(exercise)
        if key not in known:
            return f"--exercise: expected one of {', '.join(known)}; got {exercise!r}"
    if os.path.isdir(path):
        return None
    try:
        sub = source.load(path)
    except (OSError, ValueError, UnicodeDecodeError) as exc:
        return f"{path}: {exc}"
    if exercise is None and sub.exercise is None:
        try:
            infer(sub.source)
        except ValueError:
            return (
                f"{path} is not an exercise: it has no tinyrl exercise metadata and defines "
                f"none of an exercise's functions (a lecture notebook?); grade "
                f"exercises/NN_topic.ipynb, or pass --exercise NN"
            )
    elif exercise is None and sub.exercise not in known:
        return f"{path}: its metadata names exercise {sub.exercise!r}, which does not exist"
    return None


def exercises_command(
    action, *, solutions="solutions", exercises="exercises", tool=None, out=None, secret=None
) -> int:
    """``build`` writes exercises/, ``check`` reports stale files (exit 1), ``export`` writes
    the solution notebooks with nbgrader's or otter-grader's metadata into ``out``, or
    (``tool="gradescope"``) one Gradescope autograder zip per exercise, salted with
    ``secret`` (a fresh random one by default). Export without solutions is exit 1."""
    if action == "build":
        try:
            for written in pipeline.build(solutions, exercises):
                print(f"wrote {written}")
        except ValueError as exc:
            print(f"tinyrl exercises build: {exc}", file=sys.stderr)
            return 1
        return 0
    if action == "check":
        problems = pipeline.stale(solutions, exercises)
        for problem in problems:
            print(problem)
        if problems:
            print("run `tinyrl exercises build` to regenerate exercises/")
        return 1 if problems else 0
    if action == "export":
        found = list(pipeline.pairs(solutions, out))
        if not found:
            print(
                f"tinyrl exercises export: no solution notebooks (NN_*.ipynb) in {solutions!r}",
                file=sys.stderr,
            )
            return 1
        if tool == "gradescope":
            from tinyrl.grading.gradescope import export_bundles

            for written in export_bundles(solutions, out, secret=secret):
                print(f"wrote {written}")
            return 0
        convert = {"nbgrader": pipeline.to_nbgrader, "otter": pipeline.to_otter}[tool]
        os.makedirs(out, exist_ok=True)
        for solution, _ in found:
            target = os.path.join(out, os.path.basename(solution))
            with open(target, "w", encoding="utf-8") as f:
                f.write(pipeline.dumps(convert(pipeline.read_notebook(solution))))
            print(f"wrote {target}")
        return 0
    raise ValueError(f"action must be 'build', 'check' or 'export'; got {action!r}")
