"""Images of what a network sees and learns: weight tiles and grids of digits.

Two figures of the neural-network lectures:

- :func:`weight_images` shows each hidden unit's first-layer weights as a picture of the
  input, one tile per unit (the "what does a neuron look for" picture of the Pong talk);
- :func:`digit_grid` shows images with their true and predicted labels, wrong ones in red;
  :func:`misclassified_grid` picks the mistakes for you.

Both draw ONE mosaic image on one axes (tiles separated by a blank line of pixels) rather
than a subplot per tile: hundreds of tiles stay fast to draw and small to store.

>>> import numpy as np
>>> tiles = tile_mosaic(np.ones((5, 2, 3)), n_cols=3)   # 5 tiles of 2x3 on a 2x3 grid
>>> tiles.shape, int(np.isnan(tiles).sum())
((5, 11), 25)
"""

import math

import matplotlib.pyplot as plt
import numpy as np

from tinyrl._checks import check_choice, check_int

__all__ = ["tile_mosaic", "weight_images", "digit_grid", "misclassified_grid"]


def tile_mosaic(tiles, *, n_cols, pad=1):
    """Arrange equally sized 2-D tiles on a grid, padded with NaN (drawn as background).

    Parameters
    ----------
    tiles : ndarray of shape (n, h, w)
    n_cols : int
        Tiles per row; the last row is filled with NaN tiles.
    pad : int
        Blank pixels between neighbouring tiles.

    Returns
    -------
    mosaic : ndarray of shape (rows * (h + pad) - pad, n_cols * (w + pad) - pad)
    """
    tiles = np.asarray(tiles, dtype=float)
    if tiles.ndim != 3:
        raise ValueError(f"tiles must have shape (n, h, w), got shape {tiles.shape}")
    n_cols = check_int("n_cols", n_cols, low=1)
    pad = check_int("pad", pad, low=0)
    n, h, w = tiles.shape
    n_rows = math.ceil(n / n_cols)
    padded = np.full((n_rows * n_cols, h + pad, w + pad), np.nan)
    padded[:n, :h, :w] = tiles
    # (rows, cols, h+pad, w+pad) -> (rows, h+pad, cols, w+pad): tile rows become pixel rows
    grid = padded.reshape(n_rows, n_cols, h + pad, w + pad).transpose(0, 2, 1, 3)
    mosaic = grid.reshape(n_rows * (h + pad), n_cols * (w + pad))
    return mosaic[: mosaic.shape[0] - pad, : mosaic.shape[1] - pad]


def _image_shape(n_pixels, image_shape):
    """The (h, w) of an image with `n_pixels` pixels: given, or the square root."""
    if image_shape is None:
        side = math.isqrt(n_pixels)
        if side * side != n_pixels:
            raise ValueError(f"image_shape is needed: {n_pixels} pixels are not a square image")
        return side, side
    h, w = image_shape
    if h * w != n_pixels:
        raise ValueError(
            f"image_shape {tuple(image_shape)} has {h * w} pixels, "
            f"the data has {n_pixels} per image"
        )
    return int(h), int(w)


def _axes(ax, figsize):
    if ax is None:
        _, ax = plt.subplots(figsize=figsize)
    ax.set_xticks([])
    ax.set_yticks([])
    return ax


def weight_images(
    weights,
    *,
    image_shape=None,
    n_cols=None,
    scale="tile",
    cmap="RdBu_r",
    ax=None,
    title="First-layer weights: a tile per hidden unit",
):
    """Show first-layer weights as images: tile j is column j of `weights` reshaped.

    Red pixels raise unit j's input z_j = sum_k w_kj x_k + b_j when they are bright, blue
    pixels lower it; white is a weight near 0 (e.g. pixels that L1 switched off).

    Parameters
    ----------
    weights : ndarray of shape (n_in, n_units)
        A Dense layer's ``W`` (inputs by units, tinyrl's batch-first convention).
    image_shape : tuple (h, w), optional
        The input image's shape; default a square of sqrt(n_in) pixels.
    n_cols : int, optional
        Tiles per row; default about sqrt(n_units).
    scale : {"tile", "global"}
        "tile" scales each tile by its own largest ``|w|`` (shows every unit's pattern);
        "global" uses one scale for all (shows which units have large weights).
    cmap : str
        A diverging colormap, so that 0 sits in the middle.
    ax : matplotlib Axes, optional
    title : str or None

    Returns
    -------
    ax : matplotlib Axes
    """
    weights = np.asarray(weights, dtype=float)
    if weights.ndim != 2:
        raise ValueError(f"weights must have shape (n_in, n_units), got shape {weights.shape}")
    check_choice("scale", scale, ("tile", "global"))
    n_in, n_units = weights.shape
    h, w = _image_shape(n_in, image_shape)
    tiles = weights.T.reshape(n_units, h, w)  # (n_units, h, w)
    axis = (1, 2) if scale == "tile" else None
    largest = np.abs(tiles).max(axis=axis, keepdims=True)
    tiles = tiles / np.where(largest > 0, largest, 1.0)  # in [-1, 1]
    n_cols = n_cols or math.ceil(math.sqrt(n_units))
    mosaic = tile_mosaic(tiles, n_cols=n_cols)
    ax = _axes(ax, figsize=(max(4.5, 0.9 * n_cols + 1.5), 0.9 * math.ceil(n_units / n_cols) + 0.8))
    colours = plt.get_cmap(cmap).with_extremes(bad="0.6")  # grey gaps: white means w=0
    image = ax.imshow(mosaic, cmap=colours, vmin=-1, vmax=1, interpolation="nearest")
    ax.figure.colorbar(
        image, ax=ax, fraction=0.04, label="w / max|w|" + (" per tile" if scale == "tile" else "")
    )
    if title:
        ax.set_title(title, fontsize=10)
    return ax


def digit_grid(
    images,
    labels=None,
    predictions=None,
    *,
    image_shape=None,
    n_cols=10,
    max_images=50,
    cmap="gray_r",
    ax=None,
    title=None,
):
    """Show images on a grid, each captioned with its label (and prediction; wrong in red).

    Parameters
    ----------
    images : ndarray of shape (n, n_pixels) or (n, h, w)
    labels : ndarray of int, shape (n,), optional
        The true classes; captions read "3".
    predictions : ndarray of int, shape (n,), optional
        The network's classes; captions read "3 / 8" (true / predicted), red where they differ.
    image_shape : tuple (h, w), optional
        For flat images; default a square.
    n_cols : int
    max_images : int
        Only the first `max_images` are drawn.
    cmap : str
    ax : matplotlib Axes, optional
    title : str, optional

    Returns
    -------
    ax : matplotlib Axes
    """
    images = np.asarray(images, dtype=float)
    if images.ndim == 2:
        images = images.reshape(len(images), *_image_shape(images.shape[1], image_shape))
    if images.ndim != 3:
        raise ValueError(f"images must have shape (n, n_pixels) or (n, h, w), got {images.shape}")
    for name, value in (("labels", labels), ("predictions", predictions)):
        if value is not None and len(value) != len(images):
            raise ValueError(
                f"{name} must have one entry per image ({len(images)}), got {len(value)}"
            )
    n = min(len(images), check_int("max_images", max_images, low=1))
    if n == 0:
        raise ValueError("images is empty: nothing to show")
    images = images[:n]
    n_cols = min(check_int("n_cols", n_cols, low=1), n)
    n_rows = math.ceil(n / n_cols)
    h, w = images.shape[1:]
    pad = max(3, h // 2)  # room for a caption
    ax = _axes(ax, figsize=(0.8 * n_cols + 0.4, 0.95 * n_rows + 0.6))
    ax.imshow(tile_mosaic(images, n_cols=n_cols, pad=pad), cmap=cmap, interpolation="nearest")
    for i in range(n):  # one caption per drawn image (at most max_images)
        if labels is None:
            break
        row, col = divmod(i, n_cols)
        text, colour = f"{labels[i]}", "black"
        if predictions is not None:
            text += f" / {predictions[i]}"
            colour = "black" if predictions[i] == labels[i] else "red"
        ax.text(
            col * (w + pad) + w / 2 - 0.5,
            row * (h + pad) - 0.6,
            text,
            ha="center",
            va="bottom",
            fontsize=8,
            color=colour,
        )
    ax.set_ylim(n_rows * (h + pad) - pad - 0.5, -pad + 0.4)
    if title:
        ax.set_title(title)
    return ax


def misclassified_grid(images, labels, predictions, *, max_images=30, **kwargs):
    """:func:`digit_grid` of the images whose prediction differs from their label.

    Parameters
    ----------
    images : ndarray of shape (n, n_pixels) or (n, h, w)
    labels, predictions : ndarray of int, shape (n,)
    max_images : int
    **kwargs
        Passed on to :func:`digit_grid`.

    Returns
    -------
    ax : matplotlib Axes
    """
    labels, predictions = np.asarray(labels), np.asarray(predictions)
    if labels.shape != predictions.shape or labels.shape != (len(images),):
        raise ValueError(
            f"labels {labels.shape} and predictions {predictions.shape} must both "
            f"have shape ({len(images)},)"
        )
    wrong = np.flatnonzero(labels != predictions)
    if len(wrong) == 0:
        raise ValueError("no misclassified images: every prediction equals its label")
    kwargs.setdefault(
        "title", f"{len(wrong)} of {len(labels)} misclassified (caption: true / predicted)"
    )
    return digit_grid(
        np.asarray(images)[wrong],
        labels[wrong],
        predictions[wrong],
        max_images=max_images,
        **kwargs,
    )
