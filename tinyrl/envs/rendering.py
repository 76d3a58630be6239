"""RGB frames drawn with NumPy only (no pygame): a few shape fillers and the env pictures.

Images are ``ndarray of shape (height, width, 3)``, dtype uint8, row 0 at the top. Shapes
are filled by testing every pixel centre of their bounding box at once (vectorised).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["fill_rect", "fill_circle", "fill_convex_polygon", "cartpole_frame"]

WHITE, BLACK = (255, 255, 255), (0, 0, 0)
POLE, AXLE = (202, 152, 101), (129, 132, 203)  # Gymnasium's CartPole colours


def fill_rect(image, top, left, bottom, right, color):
    """Paint rows ``top:bottom`` and columns ``left:right`` (clipped to the image)."""
    h, w = image.shape[:2]
    image[max(int(top), 0) : min(int(bottom), h), max(int(left), 0) : min(int(right), w)] = color


def fill_circle(image, centre_row, centre_col, radius, color):
    """Paint the pixels whose centres lie within ``radius`` of the centre."""
    h, w = image.shape[:2]
    r0, r1 = max(int(centre_row - radius), 0), min(int(centre_row + radius) + 1, h)
    c0, c1 = max(int(centre_col - radius), 0), min(int(centre_col + radius) + 1, w)
    rows, cols = np.ogrid[r0:r1, c0:c1]
    inside = (rows + 0.5 - centre_row) ** 2 + (cols + 0.5 - centre_col) ** 2 <= radius**2
    image[r0:r1, c0:c1][inside] = color


def fill_convex_polygon(image, vertices, color):
    """Paint a convex polygon.

    Parameters
    ----------
    image : ndarray of shape (height, width, 3)
    vertices : ndarray of shape (n, 2)
        (row, col) corners in order around the polygon (either direction).
    color : tuple of 3 ints
    """
    v = np.asarray(vertices, dtype=np.float64)  # (n, 2)
    h, w = image.shape[:2]
    r0, c0 = np.maximum(np.floor(v.min(axis=0)).astype(int), 0)
    r1, c1 = np.minimum(np.ceil(v.max(axis=0)).astype(int) + 1, (h, w))
    if r0 >= r1 or c0 >= c1:
        return
    rows, cols = np.mgrid[r0:r1, c0:c1] + 0.5  # pixel centres
    edges = np.roll(v, -1, axis=0) - v  # (n, 2)
    # A point p is inside when it lies on the same side of every edge: the 2-d cross
    # product edge x (p - start) has one sign for all edges.
    cross = edges[:, 0, None, None] * (cols - v[:, 1, None, None]) - edges[:, 1, None, None] * (
        rows - v[:, 0, None, None]
    )  # (n, H', W')
    inside = np.all(cross >= 0, axis=0) | np.all(cross <= 0, axis=0)
    image[r0:r1, c0:c1][inside] = color


def cartpole_frame(x, theta, *, x_threshold=2.4, pole_half_length=0.5, width=600, height=400):
    """The CartPole picture of Gymnasium's renderer: cart, pole, axle and track.

    Parameters
    ----------
    x : float
        Cart position (m); the screen spans ``[-2 * x_threshold, 2 * x_threshold]``.
    theta : float
        Pole angle (rad), 0 = upright, positive = leaning right.

    Returns
    -------
    ndarray of shape (height, width, 3), uint8
    """
    image = np.full((height, width, 3), WHITE, dtype=np.uint8)
    scale = width / (2 * x_threshold)  # pixels per metre
    cart_col = x * scale + width / 2.0
    cart_top = height - 100  # the cart's top is 100 px above the bottom
    fill_rect(image, height - 100, 0, height - 99, width, BLACK)  # track
    fill_rect(image, cart_top, cart_col - 25, cart_top + 30, cart_col + 25, BLACK)  # cart
    axle_row = cart_top - 30 / 4.0
    pole_len, half_width = scale * 2 * pole_half_length, 5.0
    along = np.array([-math.cos(theta), math.sin(theta)])  # (row, col) unit vector up the pole
    across = np.array([math.sin(theta), math.cos(theta)])
    base = np.array([axle_row, cart_col])
    corners = [
        base - half_width * along - half_width * across,
        base - half_width * along + half_width * across,
        base + (pole_len - half_width) * along + half_width * across,
        base + (pole_len - half_width) * along - half_width * across,
    ]
    fill_convex_polygon(image, corners, POLE)
    fill_circle(image, axle_row, cart_col, half_width, AXLE)
    return image
