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
from tinyrl.grading.sandbox import CallStatus
from tinyrl.grading.spec import Exercise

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


def _short(value, limit=300) -> str:
    """A compact, truncated repr of an input or output for feedback."""
    with np.printoptions(precision=4, threshold=30, edgeitems=3, linewidth=90):
        if isinstance(value, tuple):
            text = "(" + ", ".join(_short(v, limit) for v in value) + ")"
        else:
            text = repr(value)
    text = " ".join(text.split())
    return text if len(text) <= limit else text[:limit] + " ..."


def _matches(check, mistake, output, args) -> bool:
    """Whether ``output`` is what ``mistake`` returns on ``args``."""
    try:
        return check.compare(output, check.run(mistake.impl, copy.deepcopy(args))) is None
    except Exception:  # a mistake may not apply to every input
        return False


@dataclass(frozen=True)
class CaseFailure:
    """Why one case failed: the feedback text, and whether the function is still the stub."""

    text: str
    unimplemented: bool = False


def _case_failure(check, outcome, args, expected, submission) -> CaseFailure | None:
    """Why a case fails (without the expected answer of a hidden check), or None."""
    if outcome.status is CallStatus.OK:
        try:
            reason = check.compare(outcome.output, expected)
        except Exception as exc:  # whatever the output is, it costs only this case
            reason = f"the output could not be compared ({type(exc).__name__})"
        if reason is None:
            return None
        text = f"{reason}. Input: {_short(args)}. Your output: {_short(outcome.output)}."
        return CaseFailure(text + (f" Expected: {_short(expected)}." if not check.hidden else ""))
    if outcome.status is CallStatus.ERROR:
        if outcome.type == "NotImplementedError":
            return CaseFailure(
                f"{check.function} is not implemented yet (it raises NotImplementedError)",
                unimplemented=True,
            )
        if outcome.type == "Missing":
            return CaseFailure(f"{outcome.message} (a function or class of that name)")
        if outcome.type in ("GraderProtocol", "BadOutput"):
            return CaseFailure(outcome.message)
        where = submission.where(outcome.lineno)
        if outcome.type == "MemoryError":
            outcome.message = "over the grader's memory limit"
        return CaseFailure(
            f"{check.function} raised {outcome.type}: {outcome.message}"
            + (f" ({where})" if where else "")
            + f". Input: {_short(args)}."
        )
    where = submission.where(outcome.lineno)
    return CaseFailure(outcome.message + (f" (last at {where})" if where else ""))


def _mistake(check, failing):
    """The known mistake that reproduces the most failing outputs, or None."""
    counts = [sum(_matches(check, m, o.output, a) for o, a in failing) for m in check.mistakes]
    if not counts or max(counts) == 0:
        return None
    return check.mistakes[counts.index(max(counts))]


def _score(check, outcomes, cases, expected, submission):
    passed, first, failing, statuses = 0, None, [], set()
    flagged = [o.flagged[0] for o in outcomes if o.flagged]  # the outermost tinyrl call
    for outcome, args, exp in zip(outcomes, cases, expected):
        failure = _case_failure(check, outcome, args, exp, submission)
        if failure is None:
            passed += 1
            continue
        statuses.add(outcome.status)
        first = first or failure
        if outcome.status is CallStatus.OK:
            failing.append((outcome, args))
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
    mistake = _mistake(check, failing)
    if passed == n:
        status = CheckStatus.PASS
    elif first.unimplemented:
        status = CheckStatus.UNIMPLEMENTED
    elif passed:
        status = CheckStatus.PARTIAL
    else:
        status = next(
            (worst for call, worst in _WORST_CALL_FIRST if call in statuses), CheckStatus.FAIL
        )
    feedback = "" if passed == n else f"{n - passed} of {n} cases fail; first: {first.text}"
    if mistake:
        feedback += f" It looks like {mistake.message}."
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
) -> Report:
    """Grade a loaded :class:`~tinyrl.grading.source.Submission` against ``exercise``.

    ``secret`` salts the inputs (see :func:`resolve_secret`); ``budget`` caps the wall-clock
    seconds of the whole submission (None: no cap); ``require_sandbox`` raises
    :class:`~tinyrl.grading.sandbox.SandboxMissing` rather than grade without bubblewrap.
    """
    student_id = student_id or student_id_of(sub.name)
    seed = derive_seed(exercise.id, student_id, secret)
    timeout = exercise.timeout if timeout is None else float(timeout)
    calls, plan = [], []
    for i, check in enumerate(exercise.checks):
        rng = np.random.default_rng([seed, i])  # per check: adding one shifts no other
        cases = [tuple(check.inputs(rng)) for _ in range(check.cases)]
        expected = [check.run(check.reference, copy.deepcopy(args)) for args in cases]
        ks = list(range(len(calls), len(calls) + len(cases)))
        driver = check.driver_source()
        calls += [
            sandbox.Call(
                k, i, check.function, args, driver, check.call.__name__ if check.call else None
            )
            for k, args in zip(ks, cases)
        ]
        plan.append((check, ks, cases, expected))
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
    for check, ks, cases, expected in plan:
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
        report.checks.append(_score(check, outcomes, cases, expected, sub))
    _point_to_helpers(report.checks, used)
    return report


def _point_to_helpers(results, used):
    """Tell a failing check which of the student's functions it called fail their own
    checks (``xor`` calls ``nand``): that is usually the mistake to fix first."""
    failing = {
        r.function for r in results if r.score < r.points and r.status is not CheckStatus.FLAGGED
    }
    for r in results:
        helpers = sorted((used.get(r.name, set()) & failing) - {r.function})
        if r.score < r.points and helpers and r.status is not CheckStatus.UNIMPLEMENTED:
            names = ", ".join(helpers)
            verb = "fails its own check" if len(helpers) == 1 else "fail their own checks"
            r.feedback += f" It calls your {names}, which {verb}: fix that first."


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
    secret, budget, require_sandbox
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
    )
