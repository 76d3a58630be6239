"""Exercise 41, policy regimes: the parameters that make an agent cross, risk, detour or stay.

A CS188-style *analysis* exercise on lecture 4 (``notebooks/04_mdps.py``, ``policy_regimes``):
each graded function takes no argument and returns the three parameters of an MDP,
``{"living_reward": r, "discount": gamma, "noise": p}``. The grader does not look at the
numbers: it solves the grid they define (:func:`tinyrl.envs.analysis_grids.optimal_path`)
and grades the path the optimal policy plans from the start (which exit, and whether it
runs beside the cliff). Any parameters inside the asked-for regime earn the points.

Id 41 ("lecture 4, analysis 1"): exercise ids are two digits (``Exercise``, the
``# tinyrl-exercise: NN`` header, ``solutions/NN_*.ipynb``), 04 is the MDP solvers and
10 is kept for the next lecture, so the analysis exercise of lecture 4 takes 41.
"""

import math

from tinyrl.envs.analysis_grids import optimal_path
from tinyrl.grading.spec import Check, Exercise, Mistake

KEYS = ("living_reward", "discount", "noise")

# What the agent does in each regime, in the words of the feedback.
DOES = {
    "close_risky": "takes the close exit (+1) along the cliff",
    "close_safe": "takes the close exit (+1) the long way round, away from the cliff",
    "distant_risky": "takes the distant exit (+10) along the cliff",
    "distant_safe": "takes the distant exit (+10) the long way round, away from the cliff",
    "cliff": "jumps into the cliff (-10)",
    "never": "never reaches an exit or the cliff: the episode never ends",
    "crosses": "crosses the bridge to the +10 exit",
    "stays_back": "does not cross the bridge",
}

# Why an agent ends up in a regime: the knob a student who landed there should think about.
WHY = {
    "close_risky": "a low discount or a costly step makes the +10, further away, worth "
    "less than the +1, and little noise (or a costly step) makes the short way along the "
    "cliff worth its risk",
    "close_safe": "the discount makes the +10 worth less than the +1 from the start, and "
    "noise makes a walk beside the cliff dangerous, so the agent detours",
    "distant_risky": "a discount close to 1 keeps the +10 worth more than the +1, and with "
    "little noise (or a costly step) the short way along the cliff wins",
    "distant_safe": "a discount close to 1 keeps the +10 worth more than the +1, and noise "
    "makes the walk beside the cliff dangerous, so the agent goes round",
    "cliff": "every step costs so much that ending the episode in the cliff at once is the "
    "cheapest way out",
    "never": "staying is worth more than any exit: a living reward above 0 with a discount "
    "close to 1 (with discount 1 the values diverge), or noise and a tiny discount that "
    "make every exit look out of reach",
    "stays_back": "with noise every step on the bridge may slip into the -100, and no "
    "discount or living reward makes that worth +10; the agent crosses only when a step "
    "cannot slip",
}


def _checked(params):
    """``(living_reward, discount, noise)`` from a student's answer, or a reason string."""
    if not isinstance(params, dict) or set(params) != set(KEYS):
        got = sorted(params) if isinstance(params, dict) else type(params).__name__
        return f"the answer should be a dict with keys {sorted(KEYS)} (got {got})"
    values = []
    for key in KEYS:
        value = params[key]
        if (
            isinstance(value, bool)
            or not isinstance(value, (int, float))
            or not math.isfinite(value)
        ):
            return f"{key} should be a finite number (got {value!r})"
        values.append(float(value))
    r, gamma, noise = values
    if not 0.0 < gamma <= 1.0:
        return f"discount should be in (0, 1] (got {gamma!r})"
    if gamma == 1.0 and r == 0.0:
        return (
            "with discount 1 and living reward 0 waiting costs nothing, so many policies tie, "
            "some of which never end; pick a living reward other than 0 or a discount below 1"
        )
    if not 0.0 <= noise <= 1.0:
        return f"noise should be a probability in [0, 1] (got {noise!r})"
    return r, gamma, noise


def regime(grid, params):
    """The regime the parameters put the agent in (a key of ``DOES``), or a reason string."""
    checked = _checked(params)
    if isinstance(checked, str):
        return checked
    r, gamma, noise = checked
    try:
        path = optimal_path(grid, living_reward=r, discount=gamma, noise=noise)
    except RuntimeError as error:
        return f"the grid has no solution for these parameters ({error})"
    if grid == "bridge":
        return "crosses" if path.exit == "d" else "stays_back"
    if path.exit is None:
        return "never"
    if path.exit == "x":
        return "cliff"
    return ("close" if path.exit == "n" else "distant") + (
        "_risky" if path.beside("x") else "_safe"
    )


def _compare(grid):
    def compare(output, expected):
        wanted, got = regime(grid, expected), regime(grid, output)
        if got == wanted:
            return None
        if got not in DOES:
            return got
        return (
            f"with these parameters the agent {DOES[got]}; the question asks that it {DOES[wanted]}"
        )

    return compare


def _answer(living_reward, discount, noise):
    """A reference or a mistake: a function of no argument returning these parameters."""

    def answer():
        return {"living_reward": living_reward, "discount": discount, "noise": noise}

    return answer


# One set of parameters per regime (found with policy_regimes; any in the regime would do).
DISCOUNT_GRID = {
    "close_risky": _answer(-1.0, 0.3, 0.0),
    "close_safe": _answer(0.0, 0.3, 0.2),
    "distant_risky": _answer(0.0, 0.9, 0.0),
    "distant_safe": _answer(0.0, 0.9, 0.2),
    "cliff": _answer(-5.0, 0.9, 0.2),
    "never": _answer(1.0, 1.0, 0.2),
}
BRIDGE = {"crosses": _answer(0.0, 0.9, 0.0), "stays_back": _answer(0.0, 0.9, 0.2)}


def _no_inputs(rng):
    return ()


def _question(function, grid, answers, wanted, description):
    mistakes = tuple(Mistake(got, f"{WHY[got]}", answers[got]) for got in answers if got != wanted)
    return Check(
        function,
        function,
        2,
        _no_inputs,
        answers[wanted],
        description=description,
        cases=1,
        compare=_compare(grid),
        mistakes=mistakes,
    )


EXERCISE = Exercise(
    id="41",
    title="Policy regimes: risky path, safe path, or stay forever",
    references=(),  # exploring with tinyrl.mdp (policy_regimes) is the point
    timeout=10.0,
    checks=(
        _question(
            "bridge_crossing",
            "bridge",
            BRIDGE,
            "crosses",
            "BridgeGrid: the optimal policy crosses the bridge to the +10",
        ),
        _question(
            "close_exit_risky",
            "discount",
            DISCOUNT_GRID,
            "close_risky",
            "DiscountGrid: the close exit (+1), along the cliff",
        ),
        _question(
            "close_exit_safe",
            "discount",
            DISCOUNT_GRID,
            "close_safe",
            "DiscountGrid: the close exit (+1), the long way round",
        ),
        _question(
            "distant_exit_risky",
            "discount",
            DISCOUNT_GRID,
            "distant_risky",
            "DiscountGrid: the distant exit (+10), along the cliff",
        ),
        _question(
            "distant_exit_safe",
            "discount",
            DISCOUNT_GRID,
            "distant_safe",
            "DiscountGrid: the distant exit (+10), the long way round",
        ),
        _question(
            "never_exit",
            "discount",
            DISCOUNT_GRID,
            "never",
            "DiscountGrid: avoid both exits and the cliff forever",
        ),
    ),
)
