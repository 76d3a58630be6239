"""Schedules and exploration strategies: formulas, vectorised-vs-scalar, tie breaking, errors."""

import doctest
import math

import numpy as np
import pytest

from tinyrl.agents import (
    Boltzmann,
    Constant,
    EpsilonGreedy,
    Exponential,
    Linear,
    LogDecay,
    Polynomial,
    exploration as exploration_module,
    schedules as schedules_module,
)
from tinyrl.agents.exploration import greedy_action
from tinyrl.agents.schedules import as_schedule


def test_log_decay_is_the_tutorials_formula():
    schedule = LogDecay(min_value=0.1, decay=25)
    for t in range(0, 1000, 7):  # get_explore_rate / get_lr of the GameDev Academy tutorial
        expected = max(0.1, min(1.0, 1.0 - math.log10((t + 1) / 25)))
        assert schedule(t) == pytest.approx(expected, abs=1e-15)
    assert schedule(0) == 1.0 and schedule(24) == 1.0 and schedule(10_000) == 0.1


@pytest.mark.parametrize(
    "schedule",
    [
        Constant(0.3),
        Linear(1.0, 0.1, 50),
        Exponential(1.0, 0.05, 0.9),
        LogDecay(0.01, 10),
        Polynomial(0.5, 0.8),
    ],
)
def test_array_of_times_equals_scalar_calls(schedule):
    t = np.arange(200)
    values = schedule(t)
    assert values.shape == (200,)
    assert np.allclose(values, [schedule(int(i)) for i in t], rtol=1e-14, atol=0)
    assert isinstance(schedule(3), float)
    lo, hi = schedule.bounds()
    assert np.all((values >= lo - 1e-12) & (values <= hi + 1e-12))


def test_linear_and_exponential_endpoints():
    assert Linear(1.0, 0.1, 10)(0) == 1.0
    assert Linear(1.0, 0.1, 10)(10) == pytest.approx(0.1)
    assert Linear(1.0, 0.1, 10)(1000) == pytest.approx(0.1)
    assert Exponential(1.0, 0.1, 0.5)(1) == pytest.approx(0.55)
    assert Exponential(1.0, 0.1, 0.5)(200) == pytest.approx(0.1)
    assert Polynomial(1.0, 1.0)(3) == 0.25 and Polynomial(2.0, 0.5)(0) == 2.0


@pytest.mark.parametrize(
    "make, match",
    [
        (lambda: Linear(1.0, 0.0, 0), r"^duration: expected a number > 0, got 0.0$"),
        (lambda: Exponential(1.0, 0.0, 1.5), r"^rate: expected a number in \(0, 1\], got 1.5$"),
        (lambda: LogDecay(min_value=2.0), r"^min_value: expected a number <= 1, got 2.0$"),
        (lambda: Constant(float("nan")), r"^value: expected a finite number, got nan$"),
        (
            lambda: as_schedule(1.5, "alpha", 0, 1),
            r"^alpha: expected a number in \[0, 1\], got 1.5$",
        ),
        (lambda: EpsilonGreedy(-0.1), r"^epsilon: expected a number in \[0, 1\], got -0.1$"),
        (
            lambda: EpsilonGreedy(Linear(1.5, 0.1, 10)),
            r"^epsilon: expected a schedule with values in \[0, 1\], got Linear\(.*\) with values "
            r"in \[0.1, 1.5\]$",
        ),
        (lambda: Boltzmann(0.0), r"^temperature: expected a number > 0, got 0.0$"),
    ],
)
def test_bad_schedules_raise_value_error(make, match):
    with pytest.raises(ValueError, match=match):
        make()


def test_bad_schedule_types():
    with pytest.raises(TypeError, match="^epsilon: expected a number or a tinyrl.agents.sched"):
        EpsilonGreedy(lambda t: 0.1)
    with pytest.raises(TypeError, match="^value: expected a finite number, got str '0.1'$"):
        Constant("0.1")


def test_ties_are_broken_at_random_with_the_given_rng():
    q = np.array([1.0, 0.0, 1.0, 1.0])
    picks = [greedy_action(q, np.random.default_rng(seed)) for seed in range(200)]
    assert set(picks) == {0, 2, 3}
    counts = np.bincount(picks, minlength=4)
    assert np.all(counts[[0, 2, 3]] > 40)
    rng1, rng2 = np.random.default_rng(5), np.random.default_rng(5)
    first, second = ([greedy_action(q, rng) for _ in range(20)] for rng in (rng1, rng2))
    assert first == second


@pytest.mark.parametrize("strategy", [EpsilonGreedy(0.3), Boltzmann(0.5)])
def test_sampled_frequencies_match_probabilities(strategy):
    q = np.array([0.2, 1.0, 1.0, -0.5])
    rng = np.random.default_rng(0)
    n = 20_000
    freq = np.bincount([strategy.select(q, rng) for _ in range(n)], minlength=4) / n
    p = strategy.probabilities(q)
    assert p.sum() == pytest.approx(1.0)
    assert np.abs(freq - p).max() < 0.015  # ~4 standard errors at n = 20 000


def test_epsilon_greedy_probabilities_by_hand():
    p = EpsilonGreedy(0.2).probabilities(np.array([[0.0, 3.0, 3.0], [5.0, 1.0, 2.0]]))
    e = 0.2 / 3  # epsilon / n_actions
    assert np.allclose(p, [[e, e + 0.4, e + 0.4], [e + 0.8, e, e]])
    assert np.array_equal(EpsilonGreedy(0.0).probabilities(np.zeros(4)), np.full(4, 0.25))


def test_boltzmann_is_a_stable_softmax_batched():
    q = np.array([[1000.0, 1001.0], [-1e4, -1e4], [0.0, math.log(3.0)]])
    p = Boltzmann(1.0).probabilities(q)
    assert np.all(np.isfinite(p))
    assert np.allclose(p, [[1 / (1 + math.e), math.e / (1 + math.e)], [0.5, 0.5], [0.25, 0.75]])
    assert np.allclose(Boltzmann(1e6).probabilities(q[0]), 0.5, atol=1e-3)  # hot: uniform
    assert Boltzmann(1e-3).select(q[0], np.random.default_rng(0)) == 1  # cold: greedy


def test_rate_follows_the_schedule():
    strategy = EpsilonGreedy(Linear(1.0, 0.0, 10))
    assert strategy.rate(0) == 1.0 and strategy.rate(5) == 0.5
    rng = np.random.default_rng(0)
    q = np.array([0.0, 1.0])
    assert all(strategy.select(q, rng, t=10) == 1 for _ in range(50))


def test_bad_q_values():
    with pytest.raises(
        ValueError,
        match=r"^q_values: expected an array of shape \(n_actions,\) "
        r"or \(batch, n_actions\), got shape",
    ):
        EpsilonGreedy(0.1).probabilities(np.zeros((2, 2, 2)))
    with pytest.raises(ValueError, match="select takes the q_values of one state"):
        Boltzmann(1.0).select(np.zeros((3, 2)), np.random.default_rng(0))


@pytest.mark.parametrize("module", [schedules_module, exploration_module])
def test_docstring_examples(module):
    result = doctest.testmod(module)
    assert result.attempted > 0 and result.failed == 0
