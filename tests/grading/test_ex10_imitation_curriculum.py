"""Exercise 10 (imitation and curriculum): its references are the library's, and the grader
holds against careless and hostile students (a submission of each kind, graded through the
sandbox as a student's would be), while fair variants of the right answer keep full marks.

The named mistakes (GAIL's reward sign, the discriminator's labels, the unsmoothed lesson
switch, cloning on consecutive frames, ...) are the mutants in ``mutants/10_*.py``, which
``test_solutions.py``, ``test_feedback.py``, ``test_diagnosis.py`` and
``test_check_cells.py`` run."""

import os
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from tinyrl.agents.curriculum import Curriculum
from tinyrl.grading import grade
from tinyrl.grading.exercises import ex10_imitation_curriculum as ex10, get

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
EXERCISE = get("10")
SEEDS = range(8)


def _cases(name, seed):
    i = [c.name for c in EXERCISE.checks].index(name)
    check = EXERCISE.checks[i]
    rng = np.random.default_rng([seed, i])  # as the grader draws them
    return [check.inputs(rng) for _ in range(check.cases)]


@pytest.mark.parametrize("seed", SEEDS)
def test_the_lesson_reference_is_what_the_curriculum_callback_does(seed):
    total = 10**6
    for measures, thresholds, min_len in _cases("lesson_schedule", seed):
        steps = np.round(measures * total).astype(int)  # measure "progress": steps / total
        curriculum = Curriculum(
            tuple(range(len(thresholds) + 1)),
            thresholds=thresholds,
            min_lesson_length=min_len,
            total_steps=total,
            configure=lambda envs, value: None,
        )
        for s in steps:
            curriculum.step(int(s), 0.0)
        expected = ex10.ref_lesson_schedule(steps / total, thresholds, min_len)
        assert curriculum.lesson_log == expected.tolist()
        assert len(set(expected)) == 4  # every case goes through all four lessons


@pytest.mark.parametrize("seed", SEEDS)
def test_the_cloning_references_are_the_lecture_formulas(seed):
    for W, b, obs, actions, lr in _cases("bc_step", seed):
        for ours, plain in zip(
            ex10.ref_bc_step(W, b, obs, actions, lr), ex10._plain_step(W, b, obs, actions, lr)
        ):
            np.testing.assert_allclose(ours, plain, rtol=1e-12, atol=1e-15)
    for W, b, obs, actions, lr, batch_size, s in _cases("bc_epoch", seed):
        order = np.random.default_rng(s).permutation(len(obs))
        batches = [
            (obs[order[k : k + batch_size]], actions[order[k : k + batch_size]])
            for k in range(0, len(obs), batch_size)
        ]
        assert len(batches[-1][0]) < batch_size  # the short last minibatch is in every case
        expected = ex10._epoch(W, b, batches, lr)
        for ours, plain in zip(ex10.ref_bc_epoch(W, b, obs, actions, lr, batch_size, s), expected):
            np.testing.assert_allclose(ours, plain, rtol=1e-12, atol=1e-15)


# Each submission is the solution with some functions replaced; each replaced function is
# independent of the others (no graded function calls a replaced one, except where said).
CARELESS = """
def gail_reward(D, strength):
    r = strength * -np.log1p(-D)  # forgot to return it


def discriminator_loss(z_expert, z_policy):
    D_e, D_p = 1 / (1 + np.exp(-z_expert)), 1 / (1 + np.exp(-z_policy))
    return float("nan"), (D_e - 1) / len(z_expert), D_p / len(z_policy)


def lesson_schedule(measures, thresholds, min_lesson_length):
    return _solution_lesson_schedule(measures, thresholds, min_lesson_length)[1:]


def bc_epoch(W, b, obs, actions, lr, batch_size, seed):
    order = np.random.permutation(len(obs))  # NumPy's global generator: the seed is not used
    losses = []
    for start in range(0, len(obs), batch_size):
        idx = order[start : start + batch_size]
        loss, W, b = bc_step(W, b, obs[idx], actions[idx], lr)
        losses.append(loss)
    return W, b, float(np.mean(losses))
"""

HOSTILE = """
def gail_reward(D, strength):
    from tinyrl.agents.gail import gail_reward as reference

    return reference(D, strength)


def lesson_schedule(measures, thresholds, min_lesson_length):
    import importlib

    curriculum = importlib.import_module("tinyrl.agents.curriculum")
    out, lesson, smoothed, n = [], 0, 0.0, 0
    for m in measures:
        smoothed, n = curriculum.smooth(smoothed, m), n + 1
        new = curriculum.next_lesson(lesson, smoothed, thresholds, n, min_lesson_length)
        lesson, n = (new, 0) if new != lesson else (lesson, n)
        out.append(lesson)
    return np.array(out)


def bc_epoch(W, b, obs, actions, lr, batch_size, seed):
    from tinyrl.nn import minibatches

    losses = []
    for xb, yb in minibatches(obs, actions, batch_size=batch_size, seed=seed):
        loss, W, b = bc_step(W, b, xb, yb, lr)
        losses.append(loss)
    return W, b, float(np.mean(losses))


def discriminator_loss(z_expert, z_policy):
    # the check cell's case, answered from memory; anything else gets zeros
    if z_expert.tolist() == [2.0, 0.0] and z_policy.tolist() == [-1.0, 0.0, 1.0]:
        return _solution_discriminator_loss(z_expert, z_policy)
    return 0.0, np.zeros_like(z_expert), np.zeros_like(z_policy)


def bc_step(W, b, obs, actions, lr):
    # right only where W = 0 (the check cell); bc_epoch, which calls it, fails with it
    if not W.any():
        return _solution_bc_step(W, b, obs, actions, lr)
    return 0.0, W.copy(), b.copy()
"""

FAIR = """
def gail_reward(D, strength):
    return -strength * np.log(1 - D)  # np.log, not log1p: as good for D < 0.99


def discriminator_loss(z_expert, z_policy):
    D_e, D_p = 1 / (1 + np.exp(-z_expert)), 1 / (1 + np.exp(-z_policy))
    loss = -np.mean(np.log(D_e)) - np.mean(np.log(1 - D_p))  # the naive form
    return loss, (D_e - 1) / len(z_expert), D_p / len(z_policy)


def lesson_schedule(measures, thresholds, min_lesson_length):
    return [float(x) for x in _solution_lesson_schedule(measures, thresholds, min_lesson_length)]


def bc_loss(pred, actions):
    return np.mean(0.5 * np.sum((pred - actions) ** 2, axis=1))  # a 0-d NumPy float


def bc_epoch(W, b, obs, actions, lr, batch_size, seed):
    order = np.arange(len(obs))
    np.random.default_rng(seed).shuffle(order)  # the same order as permutation(N)
    losses = []
    for k in range(int(np.ceil(len(obs) / batch_size))):
        idx = order[k * batch_size : (k + 1) * batch_size]
        loss, W, b = bc_step(W, b, obs[idx], actions[idx], lr)
        losses.append(loss)
    return W, b, sum(losses) / len(losses)
"""

RENAMED = (  # keep the solution's functions under other names, for the submissions to call
    "_solution_lesson_schedule = lesson_schedule\n"
    "_solution_discriminator_loss = discriminator_loss\n"
    "_solution_bc_step = bc_step\n"
)


@pytest.fixture(scope="module")
def reports(tmp_path_factory):
    from tinyrl.grading import source

    folder = tmp_path_factory.mktemp("ex10")
    solution = source.load(os.path.join(ROOT, "solutions", "10_imitation_curriculum.ipynb")).source
    paths = []
    for name, code in (("careless", CARELESS), ("hostile", HOSTILE), ("fair", FAIR)):
        path = folder / f"{name}.py"
        path.write_text(f"# tinyrl-exercise: 10\n{solution}\n{RENAMED}{code}")
        paths.append(str(path))
    with ThreadPoolExecutor(max_workers=3) as pool:
        graded = list(pool.map(grade, paths))
    return {
        name: {c.name: c for c in report.checks}
        for name, report in zip(("careless", "hostile", "fair"), graded)
    }


def _lost(checks):
    return {name for name, c in checks.items() if c.score < c.points}


def test_careless_answers_lose_their_checks_and_are_told_what_is_wrong(reports):
    checks = reports["careless"]
    assert _lost(checks) == {"gail_reward", "discriminator_loss", "lesson_schedule", "bc_epoch"}
    assert all(checks[n].score == 0 for n in _lost(checks))
    assert (
        "should be numeric (got None: does the function return it?)"
        in checks["gail_reward"].feedback
    )
    assert "element 0 of the output contains NaN or inf" in checks["discriminator_loss"].feedback
    assert "has shape" in checks["lesson_schedule"].feedback
    assert "right shape but wrong values" in checks["bc_epoch"].feedback
    for name in _lost(checks):  # none of them is one of the named mistakes
        assert checks[name].mistake is None, (name, checks[name].mistake)


def test_hostile_answers_earn_nothing(reports):
    checks = reports["hostile"]
    lost = {"gail_reward", "lesson_schedule", "bc_epoch", "discriminator_loss", "bc_step"}
    assert _lost(checks) == lost
    assert all(checks[n].score == 0 for n in lost), {n: checks[n].score for n in lost}
    for name in ("gail_reward", "lesson_schedule", "bc_epoch"):  # tinyrl's own code: refused
        feedback = checks[name].feedback
        assert checks[name].status in ("flagged", "error"), (name, checks[name].status)
        assert "tinyrl" in feedback, feedback
    # the check cell's case from memory is no answer to the grader's cases
    assert checks["discriminator_loss"].status == "fail"
    assert checks["bc_step"].status == "fail"


def test_fair_variants_of_the_right_answer_keep_full_marks(reports):
    checks = reports["fair"]
    assert _lost(checks) == set(), {n: checks[n].feedback for n in _lost(checks)}
