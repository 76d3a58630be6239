"""Pong figures: points per game over seeds, weight images, P(up) along a rally."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest

from tinyrl.agents import REINFORCE
from tinyrl.envs import Box, Discrete
from tinyrl.plot import plot_points_per_game, plot_rally, pong_weight_images, save_points_curve


def test_points_per_game_band_over_seeds_and_png(tmp_path):
    rng = np.random.default_rng(0)
    runs = [rng.integers(0, 22, size=n) for n in (30, 40, 35)]
    lengths = [rng.integers(800, 1200, size=len(r)) for r in runs]
    ax = plot_points_per_game(runs, lengths, window=5)
    assert ax.get_xlabel() == "moves played (millions)" and len(ax.collections) == 1  # the band
    plt.close(ax.figure)
    assert plot_points_per_game([runs[0]]).get_xlabel() == "game"
    path = save_points_curve(runs[0], tmp_path / "c.png")
    assert (tmp_path / "c.png").stat().st_size > 1000 and path.endswith("c.png")
    with pytest.raises(ValueError, match="runs: expected"):
        plot_points_per_game([np.array([])])
    plt.close("all")


def test_weight_images_and_rally():
    agent = REINFORCE(Box(-1, 1, shape=(16, 16)), Discrete(3), hidden=(10,), seed=0)
    ax = pong_weight_images(agent, n=8)
    assert "8 of the 10" in ax.get_title()
    fig = plot_rally(np.zeros((5, 16, 16)), np.linspace(0, 1, 5), n=3)
    assert len(fig.axes) == 4
    with pytest.raises(ValueError, match="same length"):
        plot_rally(np.zeros((5, 16, 16)), np.zeros(4))
    plt.close("all")
