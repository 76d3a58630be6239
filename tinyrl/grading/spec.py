"""What an exercise is: checks, each with inputs, a reference, a comparison and mistakes.

An exercise module (``tinyrl/grading/exercises/exNN_topic.py``) builds one :class:`Exercise`
from these pieces; the grader (:mod:`tinyrl.grading.grader`) does the rest. Everything here
runs in the grader process only: the student's code never sees a reference or a mistake.

A *case* is one set of arguments for the graded function, drawn from a seeded
``numpy.random.Generator``; a check runs ``cases`` of them and earns
``points * passed / cases``.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np


@dataclass(frozen=True)
class Mistake:
    """A known-wrong variant of the graded function, and what to tell a student who wrote it.

    Parameters
    ----------
    id : str
        Short name used in reports and mutant tests, e.g. ``"derivative_at_z"``.
    message : str
        The feedback, e.g. ``"your derivative looks like it was taken at z instead of at
        the activation"``.
    impl : callable
        Same signature as the check's reference; returns what the mistaken code returns.
    also : tuple of callable
        Other forms of the same mistake (``keep = rng.random(shape) < p`` and
        ``keep = rng.random(shape) >= 1 - p`` both read p as the keep probability): the
        mistake is named when the output is that of ``impl`` or of one of these.

    The grader names a mistake only when it explains every failing case of the check
    (:func:`tinyrl.grading.grader.diagnose`).
    """

    id: str
    message: str
    impl: Callable[..., Any]
    also: tuple[Callable[..., Any], ...] = ()

    @property
    def forms(self) -> tuple[Callable[..., Any], ...]:
        return (self.impl, *self.also)


MUTATES_INPUT = "mutates_input"  # the mistake id of a case that changed an argument


def allclose(rtol: float = 1e-6, atol: float = 1e-8):
    """A comparison: same structure, same shapes, values equal within tolerance.

    Returns a function ``compare(output, expected) -> str | None`` giving ``None`` when the
    output is right and otherwise a reason that does not reveal the expected values.
    """

    def compare(output, expected, where="the output"):
        if isinstance(expected, (tuple, list)):
            if not isinstance(output, (tuple, list)) or len(output) != len(expected):
                n = len(output) if isinstance(output, (tuple, list)) else "not a tuple"
                return f"{where} should be a tuple of {len(expected)} values (got {n})"
            for i, (o, e) in enumerate(zip(output, expected)):
                reason = compare(o, e, where=f"element {i} of {where}")
                if reason:
                    return reason
            return None
        if isinstance(expected, dict):
            if not isinstance(output, dict) or set(output) != set(expected):
                got = sorted(output) if isinstance(output, dict) else type(output).__name__
                return f"{where} should be a dict with keys {sorted(expected)} (got {got})"
            for key in expected:
                reason = compare(output[key], expected[key], where=f"{where}[{key!r}]")
                if reason:
                    return reason
            return None
        if expected is None:
            return None if output is None else f"{where} should be None"
        try:
            out = np.asarray(output) if output is not None else None
        except (ValueError, TypeError, OverflowError, RecursionError, MemoryError):
            return f"{where} is not an array of numbers (ragged or mixed nesting?)"
        exp = np.asarray(expected)
        numeric = out is not None and (np.issubdtype(out.dtype, np.number) or out.dtype == bool)
        if output is None:  # the commonest cause: a function without a return
            return f"{where} should be numeric (got None: does the function return it?)"
        if not numeric:
            return f"{where} should be numeric (got {type(output).__name__})"
        if out.shape != exp.shape:
            return f"{where} has shape {out.shape}; expected shape {exp.shape}"
        if not np.all(np.isfinite(out)):
            return f"{where} contains NaN or inf"
        if not np.allclose(out.astype(float), exp.astype(float), rtol=rtol, atol=atol):
            return f"{where} has the right shape but wrong values"
        return None

    return compare


@dataclass(frozen=True)
class Check:
    """One graded property of one student function.

    Parameters
    ----------
    name : str
        Unique within the exercise, e.g. ``"sigmoid_prime"``; shown in reports.
    function : str
        The name the student's code must define (a function or a class).
    points : float
        Full marks; a check earns ``points * passed_cases / cases``.
    inputs : callable
        ``inputs(rng) -> tuple`` of positional arguments for one case, drawn from the
        ``numpy.random.Generator`` given (per submission, per check).
    reference : callable
        ``reference(*args) -> expected``, tinyrl's own implementation; grader process only.
    description : str
        One line on what is checked, shown in the table.
    cases : int
        How many input sets to draw.
    compare : callable
        ``compare(output, expected) -> str | None``; default :func:`allclose`.
    mistakes : tuple of Mistake
        Known-wrong variants; a failing output equal to one names the mistake.
    call : callable or None
        A *driver*, ``call(f, *args) -> output``, for functions that need more than one
        call (update in place, then read back). A plain top-level function using only
        ``np``: its source is sent to the student's process and runs there. ``None``
        means ``f(*args)``.
    hidden : bool
        When False, the feedback of a failing case may show the expected answer (it is
        public knowledge, like a truth table); by default it never does.
    arguments : tuple of str or None
        The names of the arguments ``inputs`` returns, as the student knows them (feedback
        uses them). By default the parameters of ``call`` after its first, else those of
        ``reference``.
    mutable : tuple of str
        Arguments the function is meant to change in place (``sgd_step``'s ``params``).
        Every other argument must be unchanged after the call, or the case fails with
        "changed its argument"; an argument the reference itself changes is allowed too.
    present : callable or None
        ``present(*args) -> {name: value}``: what the feedback shows as the failing case,
        when the graded arguments are not what the student passes (a network given as
        sizes and seeds); by default ``arguments`` with ``args``.
    template : str or None
        The code after the assignments of the failing case, using their names, e.g.
        ``"layer = InvertedDropout(p, seed)\\nlayer.forward(X)"``; by default
        ``function(name, ...)`` with the names of ``present`` (or ``arguments``).
    """

    name: str
    function: str
    points: float
    inputs: Callable[[np.random.Generator], tuple]
    reference: Callable[..., Any]
    description: str = ""
    cases: int = 3
    compare: Callable[..., str | None] = field(default_factory=allclose)
    mistakes: tuple[Mistake, ...] = ()
    call: Callable[..., Any] | None = None
    hidden: bool = True
    arguments: tuple[str, ...] | None = None
    mutable: tuple[str, ...] = ()
    present: Callable[..., dict] | None = None
    template: str | None = None

    def __post_init__(self):
        if not self.name.isidentifier():
            raise ValueError(f"Check name must be an identifier; got {self.name!r}")
        if self.points <= 0:
            raise ValueError(f"Check {self.name!r}: points must be > 0; got {self.points}")
        if self.cases < 1:
            raise ValueError(f"Check {self.name!r}: cases must be >= 1; got {self.cases}")
        if self.call is not None and (
            self.call.__name__ == "<lambda>" or self.call.__qualname__ != self.call.__name__
        ):
            raise ValueError(
                f"Check {self.name!r}: call must be a top-level def, so that its "
                f"source can be sent to the student's process"
            )

    def argument_names(self) -> tuple[str, ...]:
        """The names of the arguments ``inputs`` returns (see ``arguments``)."""
        if self.arguments is not None:
            return tuple(self.arguments)
        target = self.call if self.call is not None else self.reference
        try:
            parameters = list(inspect.signature(target).parameters.values())
        except (TypeError, ValueError):
            return ()
        if self.call is not None:
            parameters = parameters[1:]
        positional = (inspect.Parameter.POSITIONAL_ONLY, inspect.Parameter.POSITIONAL_OR_KEYWORD)
        return tuple(p.name for p in parameters if p.kind in positional)

    def shown(self, args) -> tuple[dict, str]:
        """The failing case as the student sees it: ``({name: value}, code after them)``."""
        if self.present is not None:
            values = dict(self.present(*args))
        else:
            names = self.argument_names()
            if len(names) != len(args):
                names = tuple(f"arg{i}" for i in range(len(args)))
            values = dict(zip(names, args))
        return values, self.template or f"{self.function}({', '.join(values)})"

    def driver_source(self) -> str | None:
        """The driver's source code, as the student's process will run it."""
        return None if self.call is None else inspect.getsource(self.call)

    def run(self, impl, args):
        """What ``impl`` (a reference or a mistake) gives through this check's driver."""
        if self.call is None:
            return impl(*args)
        return self.call(impl, *args)


@dataclass(frozen=True)
class Exercise:
    """An exercise: an id, a title, its checks and what its student code may not call.

    Parameters
    ----------
    id : str
        Two digits, the notebook number (``"01"`` for ``solutions/01_perceptrons.ipynb``).
    title : str
        Shown in reports.
    checks : tuple of Check
    references : tuple of str
        Modules (``"tinyrl.nn"``) whose code a graded call must not run: a call that does is
        flagged and scores 0, since it would be handing in tinyrl's answer.
    timeout : float
        Default wall-clock seconds per case (``tinyrl grade --timeout`` overrides it).
    memory_mb : int
        Address-space limit of the student's process.
    allowed : tuple of str or None
        The tinyrl modules the student's code may import (``("tinyrl.envs",)``); under
        bubblewrap they, and the tinyrl modules they load, are the only part of tinyrl the
        student's process can see. ``None`` (the default): every subpackage whose loading
        needs neither a module of ``references`` nor the grader
        (:func:`tinyrl.grading.view.default_allowed`). A reference inside an allowed
        package (``tinyrl.envs.observation_wrappers`` when ``tinyrl.envs`` is allowed) stays
        visible and is only flagged when called.
    """

    id: str
    title: str
    checks: tuple[Check, ...]
    references: tuple[str, ...] = ("tinyrl",)
    timeout: float = 10.0
    memory_mb: int = 1024
    allowed: tuple[str, ...] | None = None

    def __post_init__(self):
        if not (len(self.id) == 2 and self.id.isdigit()):
            raise ValueError(f"Exercise id must be two digits like '01'; got {self.id!r}")
        names = [c.name for c in self.checks]
        if len(set(names)) != len(names):
            raise ValueError(f"Exercise {self.id}: check names repeat: {names}")
        if not self.checks:
            raise ValueError(f"Exercise {self.id}: needs at least one check")
        if self.allowed is not None and (
            isinstance(self.allowed, str)
            or not all(isinstance(m, str) and m.startswith("tinyrl") for m in self.allowed)
        ):
            raise ValueError(
                f"Exercise {self.id}: allowed: expected a tuple of tinyrl module names, "
                f"got {self.allowed!r}"
            )

    @property
    def max_score(self) -> float:
        return float(sum(c.points for c in self.checks))

    @property
    def functions(self) -> list[str]:
        """The names the student's code must define, in check order, without repeats."""
        return list(dict.fromkeys(c.function for c in self.checks))
