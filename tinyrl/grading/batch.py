"""Grade a folder of submissions in parallel, each in its own child process.

Threads only wait here: each grading runs its student's code in a separate process (see
:mod:`tinyrl.grading.sandbox`), so ``jobs`` is the number of student processes at once.
A file that cannot be read still gets a row, with the reason and a score of 0.
"""

from __future__ import annotations

import os
from concurrent.futures import ThreadPoolExecutor

from tinyrl.grading.exercises import get as get_exercise
from tinyrl.grading.grader import CheckResult, CheckStatus, Report, grade, student_id_of
from tinyrl.grading.sandbox import SandboxMissing


def submissions_in(folder) -> list[str]:
    """The ``.ipynb`` and ``.py`` files directly in ``folder``, sorted by name."""
    names = sorted(
        n for n in os.listdir(folder) if n.endswith((".ipynb", ".py")) and not n.startswith(".")
    )
    return [os.path.join(folder, n) for n in names]


def unreadable(path, exercise, reason, student_id=None) -> Report:
    """The report of a submission that could not be loaded or graded: every check 0."""
    student = student_id or student_id_of(path)
    try:
        ex = get_exercise(exercise) if exercise is not None else None
    except ValueError:
        ex = None
    if ex is None:
        return Report(
            "??", "unknown exercise", os.path.basename(path), student, 0, import_error=reason
        )
    return Report(
        ex.id,
        ex.title,
        os.path.basename(path),
        student,
        0,
        import_error=reason,
        checks=[
            CheckResult(
                c.name,
                c.function,
                c.description,
                c.points,
                0.0,
                0,
                c.cases,
                CheckStatus.ERROR,
                f"your file could not be read: {reason}",
            )
            for c in ex.checks
        ],
    )


def grade_one(path, *, exercise=None, student_id=None, timeout=None, **options) -> Report:
    """:func:`~tinyrl.grading.grader.grade`, but any failure while reading or grading this one
    file gives its own report (an error row, every check 0), never an exception; except
    :class:`~tinyrl.grading.sandbox.SandboxMissing`, which concerns the whole batch.

    ``options``: ``secret``, ``budget``, ``require_sandbox``, as for
    :func:`~tinyrl.grading.grader.grade_submission`.
    """
    try:
        return grade(path, exercise=exercise, student_id=student_id, timeout=timeout, **options)
    except SandboxMissing:
        raise
    except Exception as exc:  # one file must never stop the batch
        reason = f"{type(exc).__name__}: {exc}"
        if not isinstance(exc, (OSError, ValueError, UnicodeDecodeError)):
            reason = f"the grader failed on this file ({reason})"
        report = unreadable(path, exercise, reason, student_id)
        report.salted = bool(options.get("secret"))
        return report


def grade_folder(folder, *, exercise=None, timeout=None, jobs=1, **options) -> list[Report]:
    """Grade every submission in ``folder``; reports in file-name order.

    Parameters
    ----------
    folder : str
    exercise : str, optional
        Exercise id for all files; by default each file's own.
    timeout : float, optional
        Seconds per case.
    jobs : int
        Submissions graded at the same time (>= 1).
    options
        ``secret``, ``budget``, ``require_sandbox``; see :func:`grade_one`.
    """
    if not isinstance(jobs, int) or jobs < 1:
        raise ValueError(f"jobs must be an integer >= 1; got {jobs!r}")
    paths = submissions_in(folder)
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        return list(
            pool.map(lambda p: grade_one(p, exercise=exercise, timeout=timeout, **options), paths)
        )
