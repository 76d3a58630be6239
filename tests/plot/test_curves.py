"""Learning curves (moving average, band over seeds); Q-learning beside value iteration."""

import doctest

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest

from tinyrl.agents import QLearning, train
from tinyrl.envs import make
from tinyrl.mdp import value_iteration
from tinyrl.plot import (
    curves as curves_module,
    moving_average,
    plot_learning_curves,
    plot_q_vs_value_iteration,
    plot_training_run,
    save_learning_curve,
    stack_runs,
)


def test_moving_average_matches_a_loop():
    x = np.random.default_rng(0).normal(size=(3, 50))
    for window in (1, 4, 50, 80):
        loop = np.array(
            [[row[max(0, i - window + 1) : i + 1].mean() for i in range(50)] for row in x]
        )
        assert np.allclose(moving_average(x, window), loop)
    assert np.allclose(moving_average(x[0], 7), moving_average(x, 7)[0])


def test_moving_average_errors():
    with pytest.raises(ValueError, match="window: expected an int >= 1, got 0"):
        moving_average(np.ones(5), 0)
    with pytest.raises(TypeError, match="window: expected an int >= 1, got bool True"):
        moving_average(np.ones(5), True)
    with pytest.raises(ValueError, match=r"x must have shape \(n,\) or \(runs, n\)"):
        moving_average(np.ones((2, 2, 2)), 2)


@pytest.fixture(scope="module")
def histories():
    env = make("GridWorld-v0", layout="4x3")
    runs = []
    for seed in range(3):
        agent = QLearning(env.observation_space, env.action_space, epsilon=0.2, seed=seed)
        runs.append(train(env, agent, episodes=40 + 10 * seed, seed=seed, verbose=0))
    return runs


def test_stack_runs_cuts_to_the_shortest(histories):
    stacked = stack_runs(histories)
    assert stacked.shape == (3, 40)
    assert np.array_equal(stacked[1], histories[1].returns[:40])
    assert stack_runs(histories, "td_error").shape == (3, 40)
    assert stack_runs(np.ones(5)).shape == (1, 5)
    with pytest.raises(ValueError, match="at least one episode"):
        stack_runs([np.ones(0)])


def test_band_over_seeds_is_mean_plus_minus_std(histories):
    ax = plot_learning_curves({"Q-learning": histories, "one seed": histories[0]}, window=5)
    smooth = moving_average(stack_runs(histories), 5)
    line = ax.get_lines()[0]
    assert np.allclose(line.get_ydata(), smooth.mean(axis=0))
    band = ax.collections[0].get_paths()[0].vertices[:, 1]
    assert np.isclose(band.max(), (smooth.mean(0) + smooth.std(0)).max())
    assert np.isclose(band.min(), (smooth.mean(0) - smooth.std(0)).min())
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels == ["Q-learning (3 seeds)", "one seed"]
    assert len(ax.get_lines()) == 3  # mean, single run smoothed, single run raw
    plt.close(ax.figure)
    with pytest.raises(
        ValueError, match="band: expected one of 'std', 'minmax', 'iqr', None, got str 'IQR'"
    ):
        plot_learning_curves(histories, band="IQR")


def test_iqr_band_is_the_median_and_the_quartiles(histories):
    ax = plot_learning_curves({"Q-learning": histories}, window=5, band="iqr")
    smooth = moving_average(stack_runs(histories), 5)  # (3 seeds, n): the middle seed
    assert np.allclose(ax.get_lines()[0].get_ydata(), np.sort(smooth, axis=0)[1])
    band = ax.collections[0].get_paths()[0].vertices[:, 1]
    low, high = np.percentile(smooth, [25, 75], axis=0)
    assert np.isclose(band.max(), high.max()) and np.isclose(band.min(), low.min())
    assert not np.allclose(low, smooth.min(axis=0))  # not the min-max band
    plt.close(ax.figure)


def test_q_vs_value_iteration_marks_the_differences():
    env = make("GridWorld-v0", layout="4x3")
    solution = value_iteration(env.unwrapped.mdp(), gamma=1.0)
    fig = plot_q_vs_value_iteration(env, solution.Q, solution)
    assert fig.mismatches.size == 0 and len(fig.axes) == 2
    plt.close(fig)
    Q = solution.Q.copy()
    Q[0] = Q[0, ::-1]  # state 0: now argmax differs
    fig = plot_q_vs_value_iteration(env, Q)
    assert fig.mismatches.tolist() == [0]
    assert "1 cell(s)" in fig.axes[0].get_xlabel()
    plt.close(fig)
    with pytest.raises(ValueError, match=r"Q: expected shape \(11, n_actions\)"):
        plot_q_vs_value_iteration(env, np.zeros((5, 4)))


def test_docstring_examples():
    result = doctest.testmod(curves_module)
    assert result.attempted > 0 and result.failed == 0


def test_steps_axis_interpolates_seeds_onto_one_grid(histories):
    ax = plot_learning_curves(histories, window=5, x="steps")
    mean = ax.get_lines()[0]
    grid = mean.get_xdata()
    assert grid[0] == max(h.lengths[0] for h in histories)
    assert grid[-1] == min(h.lengths.sum() for h in histories)
    curves = [
        np.interp(grid, np.cumsum(h.lengths), moving_average(h.returns, 5)) for h in histories
    ]
    assert np.allclose(mean.get_ydata(), np.mean(curves, axis=0))
    assert ax.get_xlabel() == "environment steps"
    plt.close(ax.figure)
    single = plot_learning_curves(histories[0], window=5, x="steps")
    assert np.array_equal(single.get_lines()[0].get_xdata(), np.cumsum(histories[0].lengths))
    plt.close(single.figure)
    with pytest.raises(ValueError, match="x='steps' needs Histories"):
        plot_learning_curves(np.ones(5), x="steps")
    with pytest.raises(ValueError, match="x: expected one of 'episode', 'steps', got str 'time'"):
        plot_learning_curves(histories, x="time")


@pytest.fixture(scope="module")
def evaluated_run():
    env = make("GridWorld-v0", layout="4x3")
    agent = QLearning(env.observation_space, env.action_space, epsilon=0.2, seed=0)
    return train(
        env,
        agent,
        total_steps=300,
        seed=0,
        verbose=0,
        eval_env=make("GridWorld-v0"),
        eval_every=100,
        eval_episodes=3,
    )


def test_training_run_shows_the_evaluations_at_the_episode_they_followed(evaluated_run):
    history = evaluated_run
    ax = plot_training_run(history, window=5, eval_episodes=3, title="Q on 4x3")
    assert [t.get_text() for t in ax.get_legend().get_texts()] == [
        "training episodes (exploring)",
        "greedy evaluation (3 episodes)",
    ]
    smoothed, raw, evaluations = ax.get_lines()
    assert np.allclose(smoothed.get_ydata(), moving_average(history.returns, 5))
    assert np.array_equal(raw.get_ydata(), history.returns)
    assert len(history.eval_steps) == 3
    assert np.array_equal(evaluations.get_ydata(), history.eval_returns)
    ends = np.cumsum(history.lengths)  # step at each episode's end
    # at 1 + the number of episodes finished before the evaluation's step (one past the last
    # episode for an evaluation in the unfinished one at the end)
    expected = [1 + sum(end < step for end in ends) for step in history.eval_steps]
    assert list(evaluations.get_xdata()) == expected
    assert ax.get_title() == "Q on 4x3"
    assert ax.get_ylabel() == "return (training: moving average of 5 episodes)"
    plt.close(ax.figure)
    with pytest.raises(ValueError, match="eval_episodes: expected an int >= 1, got 0"):
        plot_training_run(history, eval_episodes=0)


def test_save_learning_curve_writes_a_png_and_closes_its_figure(evaluated_run, tmp_path):
    before = plt.get_fignums()
    path = save_learning_curve(evaluated_run, tmp_path / "curve.png", title="Q on 4x3")
    assert path == str(tmp_path / "curve.png")
    assert (tmp_path / "curve.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert plt.get_fignums() == before
