"""Figures for the course: one module per kind of figure, re-exported here.

- ``tinyrl.plot.images``     weight images, digit grids
- ``tinyrl.plot.animation``  episode recordings and animations
- ``tinyrl.plot.grid``       grid-world values and policy arrows, residuals, the 4x3 panel
- ``tinyrl.plot.curves``     learning curves: moving average, band over seeds, a run's PNG
- ``tinyrl.plot.pong``     Pong: points per game over seeds, first-layer weights, P(up) in a rally
- ``tinyrl.plot.qtable``     a learned Q-table's greedy policy and max-Q beside value iteration's
"""

from tinyrl.plot.animation import Episode, animate, frame_strip, record_episode, show_animation
from tinyrl.plot.curves import (
    moving_average,
    plot_learning_curves,
    plot_training_run,
    save_learning_curve,
    stack_runs,
)
from tinyrl.plot.grid import plot_policy_panel, plot_residuals, plot_values
from tinyrl.plot.images import digit_grid, misclassified_grid, tile_mosaic, weight_images
from tinyrl.plot.pong import plot_points_per_game, plot_rally, pong_weight_images, save_points_curve
from tinyrl.plot.qtable import plot_q_vs_value_iteration

__all__ = [
    "Episode",
    "animate",
    "frame_strip",
    "record_episode",
    "show_animation",
    "digit_grid",
    "misclassified_grid",
    "tile_mosaic",
    "weight_images",
    "plot_values",
    "plot_residuals",
    "plot_policy_panel",
    "moving_average",
    "plot_learning_curves",
    "plot_training_run",
    "save_learning_curve",
    "stack_runs",
    "plot_q_vs_value_iteration",
    "plot_points_per_game",
    "save_points_curve",
    "pong_weight_images",
    "plot_rally",
]
