"""tinyrl.plot.images: mosaics put each tile where it belongs; figures validate their input."""

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from tinyrl.plot.images import digit_grid, misclassified_grid, tile_mosaic, weight_images


def test_tile_mosaic_places_tile_k_at_row_k_div_cols_and_col_k_mod_cols():
    tiles = np.arange(5 * 2 * 3, dtype=float).reshape(5, 2, 3)
    mosaic = tile_mosaic(tiles, n_cols=3, pad=1)
    assert mosaic.shape == (2 * 3 - 1, 3 * 4 - 1)
    for k in range(5):  # loop-versus-vectorised reference
        row, col = divmod(k, 3)
        np.testing.assert_array_equal(
            mosaic[row * 3 : row * 3 + 2, col * 4 : col * 4 + 3], tiles[k]
        )
    assert np.isnan(mosaic[3:, 8:]).all()  # the missing sixth tile is background


def test_weight_images_draws_column_j_of_W_as_tile_j():
    weights = np.zeros((16, 3))
    weights[5, 1] = -2.0  # unit 1 looks at pixel (1, 1) of a 4x4 image
    ax = weight_images(weights, n_cols=3, scale="global", title=None)
    mosaic = ax.images[0].get_array()
    assert mosaic.shape == (4, 4 * 3 + 2)
    assert mosaic[1, 5 + 1] == -1.0 and np.nansum(np.abs(mosaic)) == 1.0
    plt.close("all")


def test_weight_images_explains_a_shape_that_is_not_an_image():
    with pytest.raises(ValueError, match="image_shape is needed: 10 pixels"):
        weight_images(np.zeros((10, 2)))
    with pytest.raises(ValueError, match=r"image_shape \(3, 3\) has 9 pixels, the data has 10"):
        weight_images(np.zeros((10, 2)), image_shape=(3, 3))
    with pytest.raises(
        ValueError, match="scale: expected one of 'tile', 'global', got str 'local'"
    ):
        weight_images(np.zeros((4, 2)), scale="local")


def test_tile_counts_must_be_ints():
    # n_cols=2.5 used to pass the check (int(2.5) == 2) and crash in numpy; "3" was parsed
    with pytest.raises(TypeError, match="n_cols: expected an int >= 1, got float 2.5"):
        tile_mosaic(np.ones((5, 2, 3)), n_cols=2.5)
    with pytest.raises(TypeError, match="n_cols: expected an int >= 1, got str '3'"):
        tile_mosaic(np.ones((5, 2, 3)), n_cols="3")
    with pytest.raises(ValueError, match="pad: expected an int >= 0, got -1"):
        tile_mosaic(np.ones((5, 2, 3)), n_cols=2, pad=-1)
    with pytest.raises(ValueError, match="max_images: expected an int >= 1, got 0"):
        digit_grid(np.ones((3, 16)), max_images=0)


def test_misclassified_grid_shows_only_the_mistakes_in_red():
    images = np.arange(4)[:, None] * np.ones((4, 16))
    labels, predictions = np.array([0, 1, 2, 3]), np.array([0, 2, 2, 1])
    ax = misclassified_grid(images, labels, predictions)
    captions = [(t.get_text(), t.get_color()) for t in ax.texts]
    assert captions == [("1 / 2", "red"), ("3 / 1", "red")]
    assert "2 of 4 misclassified" in ax.get_title()
    plt.close("all")


def test_digit_grid_checks_label_lengths_and_misclassified_needs_a_mistake():
    with pytest.raises(ValueError, match=r"labels must have one entry per image \(3\), got 2"):
        digit_grid(np.zeros((3, 4)), labels=[1, 2])
    with pytest.raises(ValueError, match="no misclassified images"):
        misclassified_grid(np.zeros((2, 4)), [1, 2], [1, 2])
