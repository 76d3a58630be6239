"""Feedback on one case and one check: why a case fails, which mistake explains them all.

Used by :mod:`tinyrl.grading.grader`, in the grader process. A case fails when its output
is wrong (``kind="values"``), when its output is right but the call changed one of its
arguments (``"changed"``: "sigmoid changed its argument Z"), or when it raised, timed out or
crashed. :func:`diagnose` names a known mistake only when one of its forms reproduces every
failing output; the failing case itself is shown as code (:mod:`tinyrl.grading.present`).
"""

from __future__ import annotations

import copy
from dataclasses import dataclass

import numpy as np

from tinyrl.grading import present
from tinyrl.grading.sandbox import CallStatus
from tinyrl.grading.spec import MUTATES_INPUT, Mistake

# Between a check's summary (which may quote the submission: escaped where it is shown, on one
# line) and the failing case as code (made by the grader from its own inputs, line by line).
CASE = "\nThe first failing case, to paste into a cell:\n"


def split_feedback(text) -> tuple[str, list[str]]:
    """``(summary, code lines)`` of a check's feedback (no code: an empty list)."""
    summary, marker, code = str(text).partition(CASE)
    return summary, (code.split("\n") if marker else [])


def _safe(text) -> str:
    """Text the submission controls, on one line (the table splits feedback at newlines)."""
    from tinyrl.grading.report import safe

    return safe(text)


def _same(a, b) -> bool:
    """Exactly equal structures: types, keys, shapes, dtypes and values (NaN equals NaN)."""
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return (
            isinstance(a, np.ndarray)
            and isinstance(b, np.ndarray)
            and a.shape == b.shape
            and a.dtype == b.dtype
            and bool(np.array_equal(a, b, equal_nan=a.dtype.kind in "fc"))
        )
    if isinstance(a, (tuple, list)) or isinstance(b, (tuple, list)):
        return (
            isinstance(b, type(a)) and len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
        )
    if isinstance(a, dict) or isinstance(b, dict):
        return (
            isinstance(a, dict)
            and isinstance(b, dict)
            and set(a) == set(b)
            and all(_same(a[k], b[k]) for k in a)
        )
    try:
        return bool(a == b) or bool(a != a and b != b)  # NaN, unchanged
    except Exception:
        return False


def changed_arguments(check, args, after, allowed=()) -> list[str]:
    """The names of the arguments a call changed (``after``: the arguments after it, None
    when they could not be read back), leaving out ``check.mutable`` and ``allowed``."""
    names = check.argument_names()
    if len(names) != len(args):
        names = tuple(f"argument {i + 1}" for i in range(len(args)))
    if not isinstance(after, tuple) or len(after) != len(args):
        after = (object(),) * len(args)
    free = set(check.mutable) | set(allowed)
    return [n for n, a, b in zip(names, args, after) if n not in free and not _same(a, b)]


def _matches(check, form, output, args) -> bool:
    """Whether ``output`` is what ``form`` (one form of a mistake) returns on ``args``."""
    try:
        wrong = check.run(form, copy.deepcopy(args))
        return check.compare(output, wrong) is None or _same(output, wrong)
    except Exception:  # a mistake may not apply to every input
        return False


@dataclass(frozen=True)
class CaseFailure:
    """Why one case failed: the feedback text; ``kind`` is ``"values"`` (a wrong output),
    ``"changed"`` (right output, an argument changed), ``"unimplemented"`` or ``"error"``
    (raised, timed out, crashed); ``changed`` names the arguments the call changed."""

    text: str
    kind: str = "error"
    changed: tuple = ()

    @property
    def unimplemented(self) -> bool:
        return self.kind == "unimplemented"


def _changed_sentence(check, names) -> str:
    return (
        f"{check.function} changed its argument{'s' if len(names) > 1 else ''} "
        f"{', '.join(names)}: leave the caller's arrays as they were (compute a new array, "
        f"e.g. w = w + d, not w += d)"
    )


def case_failure(check, outcome, args, expected, submission, allowed=()) -> CaseFailure | None:
    """Why a case fails (without the expected answer of a hidden check), or None."""
    if outcome.status is CallStatus.OK:
        try:
            reason = check.compare(outcome.output, expected)
        except Exception as exc:  # whatever the output is, it costs only this case
            reason = f"the output could not be compared ({type(exc).__name__})"
        changed = tuple(changed_arguments(check, args, outcome.args_after, allowed))
        if reason is None and not changed:
            return None
        parts = [reason] if reason else []
        if changed:
            parts.append(_changed_sentence(check, changed))
        text = "; ".join(parts) + f". Your output: {present.describe(outcome.output)}."
        if not check.hidden:
            text += f" Expected: {present.describe(expected)}."
        return CaseFailure(text, "values" if reason else "changed", changed)
    if outcome.status is CallStatus.ERROR:
        if outcome.type == "NotImplementedError":
            return CaseFailure(
                f"{check.function} is not implemented yet (it raises NotImplementedError)",
                "unimplemented",
            )
        if outcome.type == "Missing":
            return CaseFailure(f"{_safe(outcome.message)} (a function or class of that name)")
        if outcome.type in ("GraderProtocol", "BadOutput"):
            return CaseFailure(_safe(outcome.message))
        message = (
            "over the grader's memory limit" if outcome.type == "MemoryError" else (outcome.message)
        )
        where = submission.where(outcome.lineno)
        if where and outcome.inner_lineno is not None:
            where = (
                f"in {check.function} at {where}, inside "
                f"{_safe(outcome.inner_name)} at {submission.where(outcome.inner_lineno)}"
            )
        elif where:
            where = f"in {check.function} at {where}"
        return CaseFailure(
            f"{check.function} raised {_safe(outcome.type)}: {_safe(message)}"
            + (f" ({where})" if where else "")
        )
    where = submission.where(outcome.lineno)
    return CaseFailure(_safe(outcome.message) + (f" (last at {where})" if where else ""))


def diagnose(check, failures):
    """The known mistake that explains every failing case, or None.

    ``failures``: ``(CaseFailure, Outcome, args)`` of each failing case. A mistake is named
    only when one of its forms reproduces the output of every case whose values are wrong,
    and no case failed otherwise (raised, timed out); cases whose only fault is a changed
    argument get :data:`~tinyrl.grading.spec.MUTATES_INPUT` when nothing else failed.
    """
    if not failures or any(f.kind not in ("values", "changed") for f, _, _ in failures):
        return None
    wrong = [(o, a) for f, o, a in failures if f.kind == "values"]
    if not wrong:
        names = list(dict.fromkeys(n for f, _, _ in failures for n in f.changed))
        return Mistake(MUTATES_INPUT, _changed_sentence(check, names), None)
    for mistake in check.mistakes:
        if all(any(_matches(check, form, o.output, a) for form in mistake.forms) for o, a in wrong):
            return mistake
    return None


def case_lines(check, args, npz_path) -> str:
    """The failing case as code to paste into a cell, indented."""
    try:
        values, call = check.shown(args)
        code = present.case_code(values, call, npz_path)
    except Exception as exc:  # showing a case must never cost the grading
        return f"    (the case could not be shown: {type(exc).__name__})"
    return "\n".join("    " + line for line in code.split("\n"))
