"""Curriculum learning: lessons of rising difficulty, switched on a smoothed measure.

The thesis's curriculum (chapter 3.3.3, its ML-Agents ``config/curricula`` file)::

    measure: progress            # steps / max_steps of the training
    thresholds: [0.33, 0.66]     # lesson k -> k + 1 once the measure passes thresholds[k]
    min_lesson_length: 100       # episodes to complete in a lesson before it may change
    signal_smoothing: true       # the measure is weighted with its previous values
    parameters: config_num: [0.0, 1.0, 2.0]

With ML-Agents' smoothing (the weights of its curriculum code), each time the measure m_i
is taken (here: at every episode end),

    m~_i = 0.25 m~_{i-1} + 0.75 m_i,        m~_0 = 0

and the lesson L moves on by at most one per episode end:

    L <- L + 1   if  L < len(thresholds),  n_L >= min_lesson_length  and  m~_i > thresholds[L]

where n_L counts the episodes finished since lesson L began. The racing lessons are
:data:`tinyrl.envs.race_cars.LESSONS` (``config_number`` 0: rays see only walls and only
walls crash the car; 1: walls and obstacles; 2: walls, obstacles and cars), set with the
env's ``configure``; :class:`Curriculum` is a ``train_vector`` callback that switches them.

>>> smooth(0.0, 0.4), next_lesson(0, 0.3, (0.33, 0.66), 150, 100)
(0.30000000000000004, 0)
>>> next_lesson(0, 0.375, (0.33, 0.66), 150, 100), next_lesson(0, 0.375, (0.33, 0.66), 99, 100)
(1, 0)
"""

from __future__ import annotations

import numpy as np

from tinyrl._checks import check_bool, check_choice, check_finite_array, check_int, fail
from tinyrl.envs.race_cars import LESSONS

__all__ = ["smooth", "next_lesson", "configure_race", "Curriculum", "MEASURES"]

MEASURES = ("progress", "reward")


def smooth(previous, measure):
    """m~_i = 0.25 m~_{i-1} + 0.75 m_i: ML-Agents' ``signal_smoothing``."""
    return 0.25 * previous + 0.75 * measure


def next_lesson(lesson, measure, thresholds, episodes_in_lesson, min_lesson_length):
    """The lesson after this episode end: ``lesson + 1`` if the (smoothed) ``measure`` is
    above ``thresholds[lesson]`` and the lesson has lasted ``min_lesson_length`` episodes,
    else ``lesson``. The last lesson (``len(thresholds)``) never changes."""
    if lesson >= len(thresholds) or episodes_in_lesson < min_lesson_length:
        return lesson
    return lesson + 1 if measure > thresholds[lesson] else lesson


def configure_race(envs, config_number):
    """Set the thesis's lesson ``config_number`` (0, 1 or 2) on a RaceTrack, a
    VectorRaceTrack or a vector env of RaceTracks (each copy's ``configure``)."""
    if isinstance(config_number, bool) or config_number not in LESSONS:
        fail("config_number", f"one of {sorted(LESSONS)} (race_cars.LESSONS)", config_number)
    rays_see, collide_with = LESSONS[int(config_number)]
    targets = [envs] if callable(getattr(envs, "configure", None)) else None
    if targets is None and hasattr(envs, "envs"):  # e.g. tinyrl's SyncVectorEnv
        targets = [getattr(e, "unwrapped", e) for e in envs.envs]
    if not targets or not all(callable(getattr(t, "configure", None)) for t in targets):
        fail(
            "envs",
            "a RaceTrack, VectorRaceTrack or vector env of them (with configure)",
            envs,
            error=TypeError,
        )
    for target in targets:
        target.configure(rays_see=rays_see, collide_with=collide_with)


class Curriculum:
    """Lessons as environment parameters, switched at thresholds of a smoothed measure.

    Use it as a ``train_vector`` callback: it is called at every episode end, takes the
    measure, smooths it and, when :func:`next_lesson` says so, calls ``configure(envs,
    lessons[L])`` on the training envs.

    Parameters
    ----------
    lessons : sequence, default (0, 1, 2)
        The parameter value of each lesson (the thesis's ``config_num``).
    thresholds : sequence of float, default (0.33, 0.66)
        One per lesson change (``len(lessons) - 1``), strictly increasing.
    measure : {"progress", "reward"}, default "progress"
        ``"progress"``: environment steps so far / ``total_steps`` (the thesis's);
        ``"reward"``: the mean return of the lesson's last ``max(min_lesson_length, 1)``
        episodes.
    min_lesson_length : int, default 100
        Episodes (of all copies) to finish in a lesson before it may change.
    signal_smoothing : bool, default True
    total_steps : int, optional
        The training's budget; needed by ``measure="progress"``.
    configure : callable (envs, value) -> None, default :func:`configure_race`

    Attributes
    ----------
    lesson : int
        The current lesson's index.
    switches : list of (step, episode, lesson)
        When each lesson began (the thesis's "Lesson" graph).
    lesson_log : list of int
        The lesson at each episode end, one entry per episode.

    >>> c = Curriculum(total_steps=1000)
    >>> c.lessons, c.thresholds, c.min_lesson_length, c.signal_smoothing
    ((0, 1, 2), (0.33, 0.66), 100, True)
    """

    def __init__(
        self,
        lessons=(0, 1, 2),
        *,
        thresholds=(0.33, 0.66),
        measure="progress",
        min_lesson_length=100,
        signal_smoothing=True,
        total_steps=None,
        configure=configure_race,
    ):
        self.lessons = tuple(lessons)
        if len(self.lessons) < 1:
            fail("lessons", "at least one lesson", lessons)
        t = check_finite_array("thresholds", thresholds, shape=(None,))
        if len(t) != len(self.lessons) - 1:
            fail(
                "thresholds",
                f"{len(self.lessons) - 1} thresholds (one per lesson change "
                f"of {len(self.lessons)} lessons)",
                list(thresholds),
            )
        if np.any(np.diff(t) <= 0):
            fail("thresholds", "strictly increasing values", list(thresholds))
        self.thresholds = tuple(float(x) for x in t)
        self.measure = check_choice("measure", measure, MEASURES)
        self.min_lesson_length = check_int("min_lesson_length", min_lesson_length, low=0)
        self.signal_smoothing = check_bool("signal_smoothing", signal_smoothing)
        self.total_steps = check_int("total_steps", total_steps, low=1, allow_none=True)
        if self.measure == "progress" and self.total_steps is None:
            fail(
                "total_steps",
                "the training's budget (measure 'progress' is steps / total_steps)",
                None,
            )
        if not callable(configure):
            fail("configure", "a callable (envs, value)", configure, error=TypeError)
        self.configure = configure
        self.lesson, self.smoothed, self.episodes_in_lesson = 0, 0.0, 0
        self.switches, self.lesson_log, self._returns = [(0, 0, 0)], [], []
        self._envs = None  # the envs the current lesson was applied to

    def apply(self, envs) -> None:
        """Set the current lesson on ``envs`` (call it before training, on fresh envs)."""
        self.configure(envs, self.lessons[self.lesson])
        self._envs = envs

    def take_measure(self, steps, episode_return) -> float:
        """The raw measure m_i at an episode end (``steps`` so far, the episode's return)."""
        self._returns.append(float(episode_return))
        if self.measure == "progress":
            return steps / self.total_steps
        return float(np.mean(self._returns[-max(self.min_lesson_length, 1) :]))

    def step(self, steps, episode_return) -> bool:
        """One episode end: update the measure, maybe move to the next lesson; True if it did
        (the caller then applies it). ``train_vector`` goes through ``__call__``."""
        m = self.take_measure(steps, episode_return)
        self.smoothed = smooth(self.smoothed, m) if self.signal_smoothing else m
        self.episodes_in_lesson += 1
        new = next_lesson(
            self.lesson,
            self.smoothed,
            self.thresholds,
            self.episodes_in_lesson,
            self.min_lesson_length,
        )
        switched = new != self.lesson
        if switched:
            self.lesson, self.episodes_in_lesson, self._returns = new, 0, []
            self.switches.append((int(steps), len(self.lesson_log) + 1, new))
        self.lesson_log.append(self.lesson)
        return switched

    def __call__(self, event) -> bool:
        """The ``train_vector`` callback: never stops training (returns False)."""
        if self._envs is not event.env:  # the first call on these envs
            self.apply(event.env)
        if self.step(event.total_steps, event.episode_return):
            self.apply(event.env)
        return False
