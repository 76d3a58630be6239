"""What ``tinyrl grade`` and ``tinyrl exercises`` do (``tinyrl/cli.py`` only parses)."""

from __future__ import annotations

import json
import os
import sys
import time

from tinyrl.grading import pipeline
from tinyrl.grading.batch import grade_folder, grade_one
from tinyrl.grading.report import csv_summary, gradescope, table


def grade_command(
    path,
    *,
    exercise=None,
    timeout=None,
    gradescope_path=None,
    csv_path=None,
    jobs=1,
    student_id=None,
) -> int:
    """Grade a notebook, a ``.py`` file or a folder; print tables; write JSON/CSV if asked.

    Returns the exit code: 0 when every submission was graded (whatever its score), 2 when
    ``path`` does not exist.
    """
    if not os.path.exists(path):
        print(f"tinyrl grade: no such file or folder: {path}", file=sys.stderr)
        return 2
    start = time.monotonic()
    if os.path.isdir(path):
        reports = grade_folder(path, exercise=exercise, timeout=timeout, jobs=jobs)
    else:
        reports = [grade_one(path, exercise=exercise, student_id=student_id, timeout=timeout)]
    elapsed = time.monotonic() - start
    for report in reports:
        print(table(report), end="\n\n")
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


def exercises_command(
    action, *, solutions="solutions", exercises="exercises", tool=None, out=None
) -> int:
    """``build`` writes exercises/, ``check`` reports stale files (exit 1), ``export`` writes
    the solution notebooks with nbgrader's or otter-grader's metadata into ``out``."""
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
        convert = {"nbgrader": pipeline.to_nbgrader, "otter": pipeline.to_otter}[tool]
        os.makedirs(out, exist_ok=True)
        for solution, _ in pipeline.pairs(solutions, out):
            target = os.path.join(out, os.path.basename(solution))
            with open(target, "w", encoding="utf-8") as f:
                f.write(pipeline.dumps(convert(pipeline.read_notebook(solution))))
            print(f"wrote {target}")
        return 0
    raise ValueError(f"action must be 'build', 'check' or 'export'; got {action!r}")
