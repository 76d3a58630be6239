"""Exercise 41 grades the policy that the student's parameters produce, not the numbers."""

import re

import pytest

from tinyrl.grading.exercises import get
from tinyrl.grading.exercises.ex41_policy_regimes import regime

EXERCISE = get("41")
CHECKS = {check.name: check for check in EXERCISE.checks}


def _params(r, gamma, noise):
    return {"living_reward": r, "discount": gamma, "noise": noise}


@pytest.mark.parametrize("name", sorted(CHECKS))
def test_the_reference_passes_and_every_mistake_fails_with_what_its_agent_does(name):
    check = CHECKS[name]
    expected = check.reference()
    assert check.compare(expected, expected) is None
    for mistake in check.mistakes:
        reason = check.compare(mistake.impl(), expected)
        assert reason and reason.startswith("with these parameters the agent "), reason


@pytest.mark.parametrize(
    ("name", "answer"),
    [
        ("close_exit_risky", _params(-2.0, 0.2, 0.0)),
        ("close_exit_safe", _params(-0.1, 0.35, 0.25)),
        ("distant_exit_risky", _params(-2.0, 1.0, 0.2)),
        ("distant_exit_safe", _params(-0.05, 0.99, 0.3)),
        ("never_exit", _params(0.5, 0.99, 0.1)),
        ("bridge_crossing", _params(-0.1, 0.95, 0.0)),
    ],
)
def test_other_numbers_in_the_same_regime_earn_the_points(name, answer):
    check = CHECKS[name]
    assert answer != check.reference()
    assert check.compare(answer, check.reference()) is None


def test_the_feedback_says_what_the_agent_does_and_what_was_asked():
    check = CHECKS["distant_exit_safe"]
    reason = check.compare(_params(-0.2, 0.95, 0.0), check.reference())
    assert reason == (
        "with these parameters the agent takes the distant exit (+10) along the cliff; the "
        "question asks that it takes the distant exit (+10) the long way round, away from "
        "the cliff"
    )


@pytest.mark.parametrize(
    ("answer", "reason"),
    [
        ((0.0, 0.9, 0.0), "should be a dict with keys"),
        ({"living_reward": 0.0, "discount": 0.9}, "should be a dict with keys"),
        (_params(True, 0.9, 0.0), "living_reward should be a finite number"),
        (_params(0.0, float("nan"), 0.0), "discount should be a finite number"),
        (_params(0.0, "0.9", 0.0), "discount should be a finite number"),
        (_params(0.0, 0.0, 0.0), r"discount should be in \(0, 1\]"),
        (_params(0.0, 1.5, 0.0), r"discount should be in \(0, 1\]"),
        (_params(0.0, 0.9, -0.1), r"noise should be a probability"),
        (_params(0.0, 1.0, 0.2), "many policies tie"),
    ],
)
def test_a_malformed_answer_gets_a_reason_not_an_exception(answer, reason):
    check = CHECKS["distant_exit_safe"]
    assert re.search(reason, regime("discount", answer))
    assert re.search(reason, check.compare(answer, check.reference()))
