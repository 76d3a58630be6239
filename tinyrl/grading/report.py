"""Reports for people and for tools: a table, Gradescope's results.json, a CSV summary.

Gradescope's format (its autograder specification): top level ``score``, ``output``,
``visibility``, ``stdout_visibility``, ``execution_time`` and ``tests``, a list of
``{name, score, max_score, status, output, visibility}``.
"""

from __future__ import annotations

import csv
import io
import re
import textwrap

from tinyrl.grading.feedback import CASE, split_feedback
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


_CONTROL = re.compile(r"[\x00-\x1f\x7f-\x9f\u2028\u2029]")


def safe(text) -> str:
    """``text`` on one line, printable and encodable anywhere: control characters (newlines
    included) become ``\\n``-style escapes, lone surrogates ``\\udc80``-style ones."""
    text = str(text).encode("utf-8", "backslashreplace").decode("utf-8")
    return _CONTROL.sub(lambda m: m.group(0).encode("unicode_escape").decode("ascii"), text)


def warnings(report) -> list[str]:
    """One line per way this grading was weaker than it should be."""
    lines = []
    if not report.sandbox.startswith("bubblewrap"):
        why = report.sandbox.removeprefix("none (").removesuffix(")")
        lines.append(
            f"WARNING: not sandboxed: {why}; the submission ran behind the grader's audit "
            f"hook only (install bubblewrap)"
        )
    if not report.salted:
        lines.append(
            "WARNING: no instructor secret (--secret): the inputs are predictable from the "
            "student id"
        )
    return lines


def table(report, *, show_warnings=True) -> str:
    """A plain-text table of the checks, then the feedback of each one that lost points.

    Everything a submission controls is escaped (:func:`safe`); the input seed is not shown.
    """
    width = max([len(c.name) for c in report.checks] + [5])
    lines = [
        f"Exercise {report.exercise}: {safe(report.title)}",
        f"submission {safe(report.submission)}  (student id {safe(repr(report.student_id))})",
    ]
    if show_warnings:
        lines += warnings(report)
    if report.import_error:
        lines.append(f"Your code did not run: {safe(report.import_error)}")
    lines.append(f"{'check':<{width}}  {'points':>9}  result")
    for c in report.checks:
        score = f"{_points(c.score)}/{_points(c.points)}"
        lines.append(f"{c.name:<{width}}  {score:>9}  {_MARK[c.status]:<8} {c.description}")
    total = f"{_points(report.score)}/{_points(report.max_score)}"
    lines.append(f"{'total':<{width}}  {total:>9}")
    failed = [c for c in report.checks if c.feedback]
    if failed:
        lines.append("")
        for c in failed:  # a summary on one line (wrapped), then the failing case as code
            summary, code = split_feedback(c.feedback)
            lines.append(textwrap.fill(safe(f"{c.name}: {summary}"), 96, subsequent_indent="    "))
            lines += [CASE.strip("\n")] + [safe(line) for line in code] if code else []
    return "\n".join(lines)


def _output(feedback) -> str:
    """A check's feedback for Gradescope: the summary on one line, then the case's code."""
    summary, code = split_feedback(feedback)
    return "\n".join(
        [safe(summary)] + ([CASE.strip("\n")] + [safe(x) for x in code] if code else [])
    )


def gradescope(report, *, execution_time=None) -> dict:
    """Gradescope's results.json for one submission, as a dict."""
    tests = [
        {
            "name": f"{c.name}: {c.description}" if c.description else c.name,
            "score": c.score,
            "max_score": c.points,
            "status": "passed" if c.status is CheckStatus.PASS else "failed",
            "output": _output(c.feedback) if c.feedback else "passed",
            "visibility": "visible",
        }
        for c in report.checks
    ]
    results = {
        "score": report.score,
        "output": table(report, show_warnings=False),  # warnings go to the instructor
        "visibility": "visible",
        "stdout_visibility": "hidden",
        "tests": tests,
    }
    if execution_time is not None:
        results["execution_time"] = round(float(execution_time), 3)
    return results


def _cell(value) -> str:
    """A CSV cell a spreadsheet shows as text: escaped, and ``'`` before ``= + - @``
    (and tab or carriage return) so that it never runs as a formula."""
    text = safe(value)
    return "'" + text if text[:1] in ("=", "+", "-", "@", "\t", "\r") else text


def csv_summary(reports) -> str:
    """One row per submission: file, student id, exercise, seed, score, max, per check.

    Cells that come from a submission (file name, id, error) are :func:`_cell`-escaped.
    """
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
                _cell(r.submission),
                _cell(r.student_id),
                _cell(r.exercise),
                r.seed,
                _points(r.score),
                _points(r.max_score),
                _cell(r.import_error or ""),
                *[by_name.get(n, "") for n in names],
            ]
        )
    return out.getvalue()
