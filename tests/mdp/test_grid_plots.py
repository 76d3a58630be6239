"""tinyrl.plot.grid: the figures draw what they claim (tests live here, beside the solvers)."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pytest

from tinyrl.mdp import value_iteration
from tinyrl.plot import plot_policy_panel, plot_residuals, plot_values

envs = pytest.importorskip("tinyrl.envs")


@pytest.fixture
def room():
    world = envs.make("GridWorld-v0", layout="4x3").unwrapped
    return world, value_iteration(world.mdp(), tol=1e-10)


def test_values_show_numbers_arrows_and_exits(room, tmp_path):
    world, sol = room
    fig, ax = plt.subplots()
    assert plot_values(world, sol.V, sol.policy, ax=ax) is ax
    texts = [t.get_text() for t in ax.texts]
    assert "0.81" in texts and "0.39" in texts and "+1" in texts and "-1" in texts
    quiver = [c for c in ax.collections if isinstance(c, matplotlib.quiver.Quiver)][0]
    assert quiver.N == 9  # one arrow per non-terminal state
    assert len(ax.patches) == 3  # two exits and one wall
    fig.savefig(tmp_path / "values.png")
    plt.close(fig)


def test_values_reject_a_wrong_shape(room):
    world, _ = room
    with pytest.raises(ValueError, match=r"V: expected shape \(11,\) for this world, got \(3,\)"):
        plot_values(world, np.zeros(3))


def test_residuals_are_drawn_on_a_log_scale(room):
    _, sol = room
    fig, ax = plt.subplots()
    plot_residuals({"synchronous": sol, "array": sol.residuals}, ax=ax, tol=1e-10)
    assert ax.get_yscale() == "log" and len(ax.lines) == 3
    assert np.allclose(ax.lines[0].get_ydata(), sol.residuals)
    plt.close(fig)


def test_the_lectures_panel_has_four_policies_and_flags_the_diverging_one():
    fig = plot_policy_panel()
    titles = [a.get_title() for a in fig.axes]
    assert len(fig.axes) == 4 and "values diverge" in titles[3]
    assert all("optimal policy" in t for t in titles[:3])
    with pytest.raises(ValueError, match="living_rewards: expected 4 values"):
        plot_policy_panel((-2.0, 0.1))
    plt.close("all")
