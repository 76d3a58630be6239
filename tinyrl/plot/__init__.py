"""Figures for the course: one module per kind of figure, re-exported here.

- ``tinyrl.plot.images``     weight images, digit grids
- ``tinyrl.plot.animation``  episode recordings and animations
- ``tinyrl.plot.grid``       grid-world values and policy arrows, residuals, the 4x3 panel
"""

from .animation import Episode, animate, frame_strip, record_episode, show_animation
from .grid import plot_policy_panel, plot_residuals, plot_values
from .images import digit_grid, misclassified_grid, tile_mosaic, weight_images

__all__ = [
    "Episode", "animate", "frame_strip", "record_episode", "show_animation",
    "digit_grid", "misclassified_grid", "tile_mosaic", "weight_images",
    "plot_values", "plot_residuals", "plot_policy_panel",
]
