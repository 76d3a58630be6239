"""Grade one submission: draw inputs, run the student's code in a child, compare, explain.

For every check the grader, in this process, draws ``cases`` input sets from a generator
seeded by the exercise id and the student id, computes the reference answer with tinyrl's
own code and, on a failing case, what each known mistake would have returned. The child
process only ever receives the inputs. The score of a check is
``points * passed_cases / cases``; a check whose call ran tinyrl's reference scores 0.
"""

from __future__ import annotations

import copy
import hashlib
import hmac
import os
from dataclasses import dataclass, field
from enum import Enum

import numpy as np

from tinyrl.grading import isolation, sandbox, source
from tinyrl.grading.exercises import get as get_exercise, infer as infer_exercise
from tinyrl.grading.feedback import (
    CASE,
    case_failure,
    case_lines,
    changed_arguments,
    diagnose,
)
from tinyrl.grading.sandbox import CallStatus
from tinyrl.grading.spec import MUTATES_INPUT, Exercise

SECRET_VARIABLE = "TINYRL_GRADING_SECRET"
BUDGET = 120.0  # default wall-clock seconds for one whole submission


def derive_seed(exercise_id: str, student_id: str, secret: str | None = None) -> int:
    """A 32-bit seed from the exercise, the student and the instructor's secret: same
    student, same inputs; without the secret nobody can compute them."""
    message = f"tinyrl:{exercise_id}:{student_id}".encode()
    if secret:
        digest = hmac.new(str(secret).encode(), message, hashlib.sha256).digest()
    else:
        digest = hashlib.sha256(message).digest()
    return int.from_bytes(digest[:4], "little")


def resolve_secret(secret=None, secret_file=None) -> str | None:
    """The instructor's secret: ``secret``, else the first line of ``secret_file``, else the
    environment variable ``TINYRL_GRADING_SECRET``; None when there is none."""
    if secret:
        return str(secret)
    if secret_file:
        with open(secret_file, encoding="utf-8") as f:
            text = f.readline().strip()
        if not text:
            raise ValueError(
                f"secret_file: expected a secret on its first line, got {secret_file!r}"
            )
        return text
    return os.environ.get(SECRET_VARIABLE) or None


def student_id_of(name: str) -> str:
    """The default student id: the file name without its extension."""
    return os.path.splitext(os.path.basename(name))[0]


class CheckStatus(str, Enum):
    """How one check went; the table marks each (:mod:`tinyrl.grading.report`).

    A ``str`` enum: ``CheckStatus.PASS == "pass"``, and it prints as its value.
    """

    PASS = "pass"  # every case passed
    PARTIAL = "partial"  # some cases passed
    FAIL = "fail"  # no case passed: wrong outputs
    UNIMPLEMENTED = "unimplemented"  # the first failing case raised NotImplementedError
    ERROR = "error"  # no case passed, one raised (or the code did not run)
    TIMEOUT = "timeout"  # no case passed, one ran out of time
    CRASH = "crash"  # no case passed, one killed its process
    FLAGGED = "flagged"  # a call ran tinyrl's own implementation: scores 0

    def __str__(self):
        return self.value


# A check that passes no case takes the status of the worst call among its failing cases.
_WORST_CALL_FIRST = (
    (CallStatus.TIMEOUT, CheckStatus.TIMEOUT),
    (CallStatus.CRASH, CheckStatus.CRASH),
    (CallStatus.ERROR, CheckStatus.ERROR),
)


@dataclass
class CheckResult:
    """How one check went: its score and :class:`CheckStatus`, and feedback if it lost points."""

    name: str
    function: str
    description: str
    points: float
    score: float
    passed: int
    cases: int
    status: CheckStatus
    feedback: str = ""
    mistake: str | None = None


@dataclass(repr=False)
class Report:
    """A graded submission; see :mod:`tinyrl.grading.report` for its table and JSON forms."""

    exercise: str
    title: str
    submission: str
    student_id: str
    seed: int
    checks: list = field(default_factory=list)
    import_error: str | None = None
    sandbox: str = "bubblewrap"  # or "none (<why>)": the child ran behind the audit hook only
    salted: bool = True  # False: no instructor secret, the inputs are predictable

    @property
    def score(self) -> float:
        return round(sum(c.score for c in self.checks), 6)

    @property
    def max_score(self) -> float:
        return round(sum(c.points for c in self.checks), 6)

    def __repr__(self):
        return (
            f"<Report exercise {self.exercise} {self.submission}: "
            f"{self.score:g}/{self.max_score:g}>"
        )

    def table(self, show_warnings=True) -> str:
        from tinyrl.grading.report import table

        return table(self, show_warnings=show_warnings)


def score_check(check, outcomes, cases, expected, submission, allowed=None, npz_path=None):
    """The :class:`CheckResult` of one check from the ``Outcome`` of each of its cases."""
    passed, first, failures, statuses = 0, None, [], set()
    flagged = [o.flagged[0] for o in outcomes if o.flagged]  # the outermost tinyrl call
    allowed = allowed or [()] * len(cases)
    for outcome, args, exp, free in zip(outcomes, cases, expected, allowed):
        failure = case_failure(check, outcome, args, exp, submission, free)
        if failure is None:
            passed += 1
            continue
        statuses.add(outcome.status)
        first = first or (failure, args)
        failures.append((failure, outcome, args))
    n = check.cases
    if flagged:
        return CheckResult(
            check.name,
            check.function,
            check.description,
            check.points,
            0.0,
            0,
            n,
            CheckStatus.FLAGGED,
            f"{check.function} runs tinyrl's own implementation "
            f"({flagged[0]}); write it yourself. This check scores 0.",
        )
    mistake = diagnose(check, failures)
    if passed == n:
        status = CheckStatus.PASS
    elif first[0].unimplemented:
        status = CheckStatus.UNIMPLEMENTED
    elif passed:
        status = CheckStatus.PARTIAL
    else:
        status = next(
            (worst for call, worst in _WORST_CALL_FIRST if call in statuses), CheckStatus.FAIL
        )
    feedback = ""
    if passed < n:
        feedback = f"{n - passed} of {n} cases fail; first: {first[0].text}"
        if mistake and mistake.id != MUTATES_INPUT:
            feedback += f" It looks like {mistake.message}."
        if not first[0].unimplemented and "defines no" not in first[0].text:
            feedback += CASE + case_lines(check, first[1], npz_path)
    return CheckResult(
        check.name,
        check.function,
        check.description,
        check.points,
        round(check.points * passed / n, 6),
        passed,
        n,
        status,
        feedback,
        mistake.id if mistake else None,
    )


def draw_cases(check, seed, index):
    """The cases of the ``index``-th check for this seed: ``(cases, expected, allowed)``,
    ``allowed`` naming per case the arguments the reference itself changes."""
    rng = np.random.default_rng([seed, index])  # per check: adding one shifts no other
    cases = [tuple(check.inputs(rng)) for _ in range(check.cases)]
    expected, allowed = [], []
    for args in cases:
        mine = copy.deepcopy(args)
        expected.append(check.run(check.reference, mine))
        allowed.append(changed_arguments(check, args, mine))
    return cases, expected, allowed


def grade_submission(
    sub: source.Submission,
    exercise: Exercise,
    *,
    student_id=None,
    timeout=None,
    import_timeout=30.0,
    secret=None,
    budget=BUDGET,
    require_sandbox=False,
    cases_dir=None,
) -> Report:
    """Grade a loaded :class:`~tinyrl.grading.source.Submission` against ``exercise``.

    ``secret`` salts the inputs (see :func:`resolve_secret`); ``budget`` caps the wall-clock
    seconds of the whole submission (None: no cap); ``require_sandbox`` raises
    :class:`~tinyrl.grading.sandbox.SandboxMissing` rather than grade without bubblewrap.
    ``cases_dir``: a folder where the arguments of a failing case too long to show inline
    are saved (``<submission>_<check>_case.npz``, loaded by the case's first line); None
    shows them inline in full.
    """
    student_id = student_id or student_id_of(sub.name)
    seed = derive_seed(exercise.id, student_id, secret)
    timeout = exercise.timeout if timeout is None else float(timeout)
    calls, plan = [], []
    for i, check in enumerate(exercise.checks):
        cases, expected, allowed = draw_cases(check, seed, i)
        ks = list(range(len(calls), len(calls) + len(cases)))
        driver = check.driver_source()
        calls += [
            sandbox.Call(
                k, i, check.function, args, driver, check.call.__name__ if check.call else None
            )
            for k, args in zip(ks, cases)
        ]
        plan.append((check, ks, cases, expected, allowed))
    result = sandbox.run(
        sub.source,
        calls,
        timeout=timeout,
        import_timeout=import_timeout,
        memory_mb=exercise.memory_mb,
        references=sandbox.reference_roots(exercise.references),
        allowed=isolation.allowed_modules(exercise),
        budget=budget,
        require_sandbox=require_sandbox,
    )
    report = Report(exercise.id, exercise.title, sub.name, student_id, seed)
    report.sandbox, report.salted = result.sandbox, bool(secret)
    if result.import_failure is not None:
        f = result.import_failure
        where = sub.where(f.lineno)
        report.import_error = f"{f.type + ': ' if f.type else ''}{f.message}" + (
            f" ({where})" if where else ""
        )
    used = {}
    for check, ks, cases, expected, allowed in plan:
        if result.import_failure is not None:
            report.checks.append(
                CheckResult(
                    check.name,
                    check.function,
                    check.description,
                    check.points,
                    0.0,
                    0,
                    check.cases,
                    CheckStatus.ERROR,
                    f"your code did not run: {report.import_error}",
                )
            )
            continue
        outcomes = [result.outcomes[k] for k in ks]
        used[check.name] = {f for o in outcomes for f in o.used}
        npz = None
        if cases_dir is not None:
            npz = os.path.join(cases_dir, f"{student_id_of(sub.name)}_{check.name}_case.npz")
        report.checks.append(score_check(check, outcomes, cases, expected, sub, allowed, npz))
    _point_to_helpers(report.checks, used, exercise)
    return report


def _point_to_helpers(results, used, exercise):
    """Tell a failing check which of the student's functions it called fail their own
    checks (``xor`` calls ``nand``): that is usually the mistake to fix first. A mistake
    of the check itself is not named then: a helper's fault can look like one by chance."""
    messages = {(c.name, m.id): m.message for c in exercise.checks for m in c.mistakes}
    failing = {
        r.function for r in results if r.score < r.points and r.status is not CheckStatus.FLAGGED
    }
    for r in results:
        helpers = sorted((used.get(r.name, set()) & failing) - {r.function})
        if r.score < r.points and helpers and r.status is not CheckStatus.UNIMPLEMENTED:
            names = ", ".join(helpers)
            verb = "fails its own check" if len(helpers) == 1 else "fail their own checks"
            summary, newline, code = r.feedback.partition(CASE)
            if (r.name, r.mistake) in messages:
                summary = summary.replace(f" It looks like {messages[r.name, r.mistake]}.", "")
                r.mistake = None
            r.feedback = f"{summary} It calls your {names}, which {verb}: fix that first."
            r.feedback += newline + code


def grade(
    path,
    *,
    exercise=None,
    student_id=None,
    timeout=None,
    import_timeout=30.0,
    secret=None,
    budget=BUDGET,
    require_sandbox=False,
    cases_dir=None,
) -> Report:
    """Grade the notebook or ``.py`` file at ``path``.

    Parameters
    ----------
    path : str
        A ``.ipynb`` or ``.py`` submission.
    exercise : str, optional
        Exercise id (``"01"``); by default the notebook's metadata, else the exercise whose
        function names the submission defines.
    student_id : str, optional
        Seeds the inputs; by default the file name without extension.
    timeout : float, optional
        Seconds per case; by default the exercise's.
    import_timeout : float
        Seconds for running the submission's top-level code (cells), once per child.
    secret, budget, require_sandbox, cases_dir
        As for :func:`grade_submission`.
    """
    sub = source.load(path)
    exercise_id = exercise or sub.exercise or infer_exercise(sub.source)
    return grade_submission(
        sub,
        get_exercise(exercise_id),
        student_id=student_id,
        timeout=timeout,
        import_timeout=import_timeout,
        secret=secret,
        budget=budget,
        require_sandbox=require_sandbox,
        cases_dir=cases_dir,
    )
