"""Exercises 04-06 and 10 in the grader process, without a sandbox: every form of every known
mistake is the mistake :func:`~tinyrl.grading.feedback.diagnose` names on its own outputs,
whatever the student id (the label must not depend on the seed), and every check whose
function takes a discount has a case with gamma < 1 (gamma = 1 hides a forgotten one).
The mutants (tests/grading/test_solutions.py) then show the same through the sandbox."""

import copy
from types import SimpleNamespace

import numpy as np
import pytest

from tinyrl.grading.exercises import get
from tinyrl.grading.feedback import CaseFailure, diagnose

EXERCISE_IDS = ("04", "05", "06", "10")
SEEDS = (0, 1)  # student seeds, as derive_seed would give them
CHECKS = [(e, c.name) for e in EXERCISE_IDS for c in get(e).checks]


def _check(exercise_id, name):
    return next(c for c in get(exercise_id).checks if c.name == name)


class _Case(tuple):
    """A case that deepcopy leaves as it is, so that outputs can be cached by case."""

    def __deepcopy__(self, memo):
        return self


class _Cached:
    """The check as diagnose sees it, each (form, case) run once (policy iteration with a
    mistaken improvement runs its 1000 iterations)."""

    def __init__(self, check):
        self.check, self.outputs = check, {}
        self.mistakes, self.compare, self.function = check.mistakes, check.compare, check.function

    def run(self, form, case):
        key = (form, id(case))
        if key not in self.outputs:
            with np.errstate(all="ignore"):
                self.outputs[key] = self.check.run(form, copy.deepcopy(tuple(case)))
        return self.outputs[key]


def _cases(exercise_id, check, seed):
    i = [c.name for c in get(exercise_id).checks].index(check.name)
    rng = np.random.default_rng([seed, i])  # as grade_submission draws them
    return [tuple(check.inputs(rng)) for _ in range(check.cases)]


DISCOUNTED = [(e, n) for e, n in CHECKS if "gamma" in _check(e, n).argument_names()]


@pytest.mark.parametrize(("exercise_id", "name"), DISCOUNTED)  # only checks that take a gamma
def test_a_check_with_a_discount_has_a_case_with_gamma_below_one(exercise_id, name):
    check = _check(exercise_id, name)
    names = check.argument_names()
    for seed in (*SEEDS, 2, 3, 4):
        gammas = [case[names.index("gamma")] for case in _cases(exercise_id, check, seed)]
        assert min(gammas) < 1, f"{name}: every case has gamma = 1 for seed {seed}: {gammas}"


@pytest.mark.parametrize(("exercise_id", "name"), CHECKS)
def test_every_form_of_every_mistake_is_named_as_itself_on_every_seed(exercise_id, name):
    check = _check(exercise_id, name)
    cached = _Cached(check)
    cases = {seed: [_Case(a) for a in _cases(exercise_id, check, seed)] for seed in SEEDS}
    expected = {
        id(a): check.run(check.reference, copy.deepcopy(tuple(a)))
        for seed in SEEDS
        for a in cases[seed]
    }
    for mistake in check.mistakes:
        for number, form in enumerate(mistake.forms):
            caught = 0
            for seed in SEEDS:
                failures = []
                for args in cases[seed]:
                    output = cached.run(form, args)
                    if check.compare(output, expected[id(args)]) is not None:
                        failure = CaseFailure("", "values")
                        failures.append((failure, SimpleNamespace(output=output), args))
                if not failures:
                    continue
                caught += 1
                named = diagnose(cached, failures)
                assert named is not None and named.id == mistake.id, (
                    f"{name}: form {number} of {mistake.id} is named "
                    f"{named.id if named else None} for seed {seed}"
                )
            assert caught, f"{name}: form {number} of {mistake.id} passes on every seed"
