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

from dataclasses import dataclass

import numpy as np

from tinyrl._checks import ArgumentTypeError, check_number, fail

__all__ = ["Schedule", "Constant", "Linear", "Exponential", "Polynomial", "LogDecay", "as_schedule"]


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
        object.__setattr__(self, "value", check_number("value", self.value))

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
        object.__setattr__(self, "start", check_number("start", self.start))
        object.__setattr__(self, "end", check_number("end", self.end))
        object.__setattr__(
            self, "duration", check_number("duration", self.duration, low=0, low_open=True)
        )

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
        object.__setattr__(self, "start", check_number("start", self.start))
        object.__setattr__(self, "end", check_number("end", self.end))
        object.__setattr__(
            self, "rate", check_number("rate", self.rate, low=0, high=1, low_open=True)
        )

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
        object.__setattr__(self, "start", check_number("start", self.start))
        object.__setattr__(self, "power", check_number("power", self.power, low=0))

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
        object.__setattr__(self, "min_value", check_number("min_value", self.min_value, high=1))
        object.__setattr__(self, "decay", check_number("decay", self.decay, low=0, low_open=True))

    def _value(self, t):
        return np.maximum(self.min_value, np.minimum(1.0, 1.0 - np.log10((t + 1) / self.decay)))

    def bounds(self):
        return self.min_value, 1.0


def as_schedule(
    value,
    name: str = "value",
    low: float | None = None,
    high: float | None = None,
    *,
    low_open: bool = False,
) -> Schedule:
    """A :class:`Schedule` from a number (made :class:`Constant`) or a schedule.

    With ``low``/``high``, every value the schedule can take must lie in [low, high] (in
    (low, high] with ``low_open``); otherwise a ``ValueError`` names ``name``, the allowed
    range and the schedule's range.
    """
    if isinstance(value, Schedule):
        schedule = value
    elif callable(value):
        fail(
            name,
            "a number or a tinyrl.agents.schedules.Schedule (wrap your own decay in a "
            "Schedule subclass)",
            value,
            error=ArgumentTypeError,
        )
    else:
        return Constant(check_number(name, value, low=low, high=high, low_open=low_open))
    lo, hi = schedule.bounds()
    if (low is not None and (lo <= low if low_open else lo < low)) or (
        high is not None and hi > high
    ):
        bounds = f"{'(' if low_open else '['}{low}, {'inf)' if high is None else f'{high}]'}"
        raise ValueError(
            f"{name}: expected a schedule with values in {bounds}, got {schedule!r} "
            f"with values in [{lo}, {hi}]"
        )
    return schedule
