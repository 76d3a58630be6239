"""Reports for people and for tools: a table, Gradescope's results.json, a CSV summary.

Gradescope's format (its autograder specification): top level ``score``, ``output``,
``visibility``, ``stdout_visibility``, ``execution_time`` and ``tests``, a list of
``{name, score, max_score, status, output, visibility}``.
"""

from __future__ import annotations

import csv
import io
import textwrap

from tinyrl.grading.grader import CheckStatus

_MARK = {
    CheckStatus.PASS: "pass",
    CheckStatus.PARTIAL: "PARTIAL",
    CheckStatus.FAIL: "FAIL",
    CheckStatus.UNIMPLEMENTED: "TODO",
    CheckStatus.ERROR: "ERROR",
    CheckStatus.TIMEOUT: "TIMEOUT",
    CheckStatus.CRASH: "CRASH",
    CheckStatus.FLAGGED: "FLAGGED",
}


def _points(x) -> str:
    return f"{x:g}"


def table(report) -> str:
    """A plain-text table of the checks, then the feedback of each one that lost points."""
    width = max([len(c.name) for c in report.checks] + [5])
    lines = [
        f"Exercise {report.exercise}: {report.title}",
        f"submission {report.submission}  (student id {report.student_id!r}, "
        f"input seed {report.seed})",
    ]
    if report.import_error:
        lines.append(f"Your code did not run: {report.import_error}")
    lines.append(f"{'check':<{width}}  {'points':>9}  result")
    for c in report.checks:
        score = f"{_points(c.score)}/{_points(c.points)}"
        lines.append(f"{c.name:<{width}}  {score:>9}  {_MARK[c.status]:<8} {c.description}")
    total = f"{_points(report.score)}/{_points(report.max_score)}"
    lines.append(f"{'total':<{width}}  {total:>9}")
    failed = [c for c in report.checks if c.feedback]
    if failed:
        lines.append("")
        for c in failed:
            lines.append(textwrap.fill(f"{c.name}: {c.feedback}", 96, subsequent_indent="    "))
    return "\n".join(lines)


def gradescope(report, *, execution_time=None) -> dict:
    """Gradescope's results.json for one submission, as a dict."""
    tests = [
        {
            "name": f"{c.name}: {c.description}" if c.description else c.name,
            "score": c.score,
            "max_score": c.points,
            "status": "passed" if c.status is CheckStatus.PASS else "failed",
            "output": c.feedback or "passed",
            "visibility": "visible",
        }
        for c in report.checks
    ]
    results = {
        "score": report.score,
        "output": table(report),
        "visibility": "visible",
        "stdout_visibility": "hidden",
        "tests": tests,
    }
    if execution_time is not None:
        results["execution_time"] = round(float(execution_time), 3)
    return results


def csv_summary(reports) -> str:
    """One row per submission: file, student id, exercise, seed, score, max, per check."""
    names = []
    for r in reports:
        names += [c.name for c in r.checks if c.name not in names]
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(
        [
            "submission",
            "student_id",
            "exercise",
            "seed",
            "score",
            "max_score",
            "import_error",
            *names,
        ]
    )
    for r in reports:
        by_name = {c.name: _points(c.score) for c in r.checks}
        writer.writerow(
            [
                r.submission,
                r.student_id,
                r.exercise,
                r.seed,
                _points(r.score),
                _points(r.max_score),
                r.import_error or "",
                *[by_name.get(n, "") for n in names],
            ]
        )
    return out.getvalue()
