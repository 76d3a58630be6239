"""Figures for the course: one module per kind of figure, re-exported here.

- ``tinyrl.plot.images``     weight images, digit grids
- ``tinyrl.plot.animation``  episode recordings and animations
"""

from .animation import Episode, animate, frame_strip, record_episode, show_animation
from .images import digit_grid, misclassified_grid, tile_mosaic, weight_images

__all__ = [
    "Episode", "animate", "frame_strip", "record_episode", "show_animation",
    "digit_grid", "misclassified_grid", "tile_mosaic", "weight_images",
]
