"""Schedules: a number (a learning rate, an exploration rate) that changes with time.

A schedule is a callable ``t -> value``, where ``t`` = 0, 1, 2, ... counts steps or episodes
(the agent decides which, see ``decay_per`` of the tabular agents). The lectures decay both
the exploration rate epsilon and the learning rate alpha: "as epsilon goes down from 1 to 0,
you explore less and less" (MIT 6.S094), and the CartPole tutorial (GameDev Academy) uses

    rate(t) = max(min_value, min(1, 1 - log10((t + 1) / decay)))

Every schedule also accepts an array of times, which is how a notebook plots it:

>>> LogDecay(min_value=0.1, decay=25)(np.array([0, 24, 100, 1000]))
array([1.        , 1.        , 0.39361863, 0.1       ])
>>> Linear(start=1.0, end=0.1, duration=10)(5)
0.55
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["Schedule", "Constant", "Linear", "Exponential", "Polynomial", "LogDecay", "as_schedule"]


def _check_finite(name: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError(f"{name} must be a number, got {type(value).__name__} {value!r}")
    if not math.isfinite(value):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return float(value)


def _check_positive(name: str, value) -> float:
    value = _check_finite(name, value)
    if value <= 0:
        raise ValueError(f"{name} must be > 0, got {value!r}")
    return value


class Schedule:
    """Base class: ``schedule(t)`` is the value at time ``t`` (a number or an array of times).

    Subclasses implement ``_value(t)`` with NumPy operations, so that it works for a scalar
    and for an ndarray of times alike; ``__call__`` returns a Python float for a scalar ``t``.
    """

    def _value(self, t: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def __call__(self, t):
        values = self._value(np.asarray(t, dtype=np.float64))
        return float(values) if np.ndim(values) == 0 else values

    def bounds(self) -> tuple[float, float]:
        """The smallest and largest value the schedule takes over all t >= 0."""
        raise NotImplementedError


@dataclass(frozen=True)
class Constant(Schedule):
    """The same value at every time: ``value``."""

    value: float

    def __post_init__(self):
        object.__setattr__(self, "value", _check_finite("value", self.value))

    def _value(self, t):
        return np.full(np.shape(t), self.value)

    def bounds(self):
        return self.value, self.value


@dataclass(frozen=True)
class Linear(Schedule):
    """From ``start`` at t = 0 to ``end`` at t = ``duration`` in a straight line, then ``end``.

    value(t) = start + (end - start) * min(t / duration, 1)
    """

    start: float = 1.0
    end: float = 0.05
    duration: float = 10_000

    def __post_init__(self):
        object.__setattr__(self, "start", _check_finite("start", self.start))
        object.__setattr__(self, "end", _check_finite("end", self.end))
        object.__setattr__(self, "duration", _check_positive("duration", self.duration))

    def _value(self, t):
        return self.start + (self.end - self.start) * np.minimum(t / self.duration, 1.0)

    def bounds(self):
        return min(self.start, self.end), max(self.start, self.end)


@dataclass(frozen=True)
class Exponential(Schedule):
    """Geometric decay from ``start`` towards ``end`` by a factor ``rate`` per time step.

    value(t) = end + (start - end) * rate**t,  with 0 < rate <= 1
    """

    start: float = 1.0
    end: float = 0.05
    rate: float = 0.999

    def __post_init__(self):
        object.__setattr__(self, "start", _check_finite("start", self.start))
        object.__setattr__(self, "end", _check_finite("end", self.end))
        rate = _check_positive("rate", self.rate)
        if rate > 1:
            raise ValueError(f"rate must be in (0, 1], got {rate!r}")
        object.__setattr__(self, "rate", rate)

    def _value(self, t):
        return self.end + (self.start - self.end) * self.rate**t

    def bounds(self):
        return min(self.start, self.end), max(self.start, self.end)


@dataclass(frozen=True)
class Polynomial(Schedule):
    """Decay as a power of time: value(t) = start / (t + 1)**power.

    With ``power = 1`` and ``t`` counting the earlier updates of one Q(s, a), alpha = 1/n makes
    Q(s, a) the plain average of its TD targets; a power in (0.5, 1] meets the conditions
    under which Q-learning converges (sum of alpha infinite, sum of alpha**2 finite).
    """

    start: float = 1.0
    power: float = 1.0

    def __post_init__(self):
        object.__setattr__(self, "start", _check_finite("start", self.start))
        power = _check_finite("power", self.power)
        if power < 0:
            raise ValueError(f"power must be >= 0, got {power!r}")
        object.__setattr__(self, "power", power)

    def _value(self, t):
        return self.start * (t + 1.0) ** -self.power

    def bounds(self):
        return min(0.0, self.start), max(0.0, self.start)


@dataclass(frozen=True)
class LogDecay(Schedule):
    """The CartPole tutorial's decay: 1 for the first ``decay`` steps, then down to a floor.

    value(t) = max(min_value, min(1, 1 - log10((t + 1) / decay)))

    It stays at 1 until t + 1 = ``decay``, falls by 1 each time t grows tenfold, and never
    goes below ``min_value``. The tutorial uses ``min_value=0.1, decay=25`` per episode for
    both the learning rate and the exploration rate.
    """

    min_value: float = 0.1
    decay: float = 25

    def __post_init__(self):
        object.__setattr__(self, "min_value", _check_finite("min_value", self.min_value))
        object.__setattr__(self, "decay", _check_positive("decay", self.decay))
        if self.min_value > 1:
            raise ValueError(f"min_value must be <= 1, got {self.min_value!r}")

    def _value(self, t):
        return np.maximum(self.min_value, np.minimum(1.0, 1.0 - np.log10((t + 1) / self.decay)))

    def bounds(self):
        return self.min_value, 1.0


def as_schedule(value, name: str = "value", low: float | None = None,
                high: float | None = None) -> Schedule:
    """A :class:`Schedule` from a number (made :class:`Constant`) or a schedule.

    With ``low``/``high``, every value the schedule can take must lie in [low, high];
    otherwise a ``ValueError`` names ``name``, the allowed range and the schedule's range.
    """
    if isinstance(value, Schedule):
        schedule = value
    elif callable(value):
        raise TypeError(f"{name} must be a number or a tinyrl.agents.schedules.Schedule, got "
                        f"the callable {value!r}; wrap your own decay in a Schedule subclass")
    else:
        schedule = Constant(_check_finite(name, value))
    lo, hi = schedule.bounds()
    if (low is not None and lo < low) or (high is not None and hi > high):
        raise ValueError(f"{name} must stay in [{low}, {high}], got a schedule with values in "
                         f"[{lo}, {hi}]: {schedule!r}")
    return schedule
