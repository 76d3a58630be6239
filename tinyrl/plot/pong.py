"""Figures of the Pong lecture: points per game over training, weight images, P(up) in a rally.

- :func:`plot_points_per_game`: points the agent won per game of 21 against the moves
  played, a moving average per seed and a band from the worst to the best seed;
- :func:`pong_weight_images`: the first layer's weight vectors as images (the talk's
  "some learn the ball, the paddles, some stay noise");
- :func:`plot_rally`: frames of a rally with the probability of "up" under each one.

The rollout animation is :func:`tinyrl.plot.record_episode` and :func:`tinyrl.plot.animate`
on ``FrameDifference(Pong(render_mode="rgb_array"))``.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from tinyrl._checks import check_int
from tinyrl.plot.curves import moving_average, save_figure
from tinyrl.plot.images import weight_images

__all__ = ["plot_points_per_game", "save_points_curve", "pong_weight_images", "plot_rally"]


def plot_points_per_game(runs, lengths=None, *, window: int = 10, labels=None, ax=None, title=None):
    """Points won per game (moving average of ``window`` games) against moves, over seeds.

    Parameters
    ----------
    runs : list of ndarray of shape (games,)
        Points won in each game, one array per seed.
    lengths : list of ndarray of shape (games,), optional
        Moves of each game; the x axis is then the moves played (the seeds are compared on
        one grid, mean line and min-max band), else the game number.
    window : int
    labels : list of str, optional
        One per run (default "seed 1", "seed 2", ...).
    ax : matplotlib Axes, optional
    title : str, optional

    Returns
    -------
    matplotlib Axes
    """
    window = check_int("window", window, low=1)
    labels = labels or [f"seed {i + 1}" for i in range(len(runs))]
    runs = [np.asarray(r, dtype=np.float64) for r in runs]
    if not runs or min(len(r) for r in runs) == 0:
        raise ValueError(
            f"runs: expected arrays of points per game, got lengths {[len(r) for r in runs]}"
        )
    ax = ax or plt.subplots(figsize=(6.5, 3.6))[1]
    curves = [moving_average(r, window) for r in runs]
    if lengths is None:
        xs = [np.arange(1, len(r) + 1) for r in runs]
        ax.set_xlabel("game")
    else:
        xs = [np.cumsum(n) / 1e6 for n in lengths]  # moves at each game's end, millions
        ax.set_xlabel("moves played (millions)")
    for i, (x, c) in enumerate(zip(xs, curves)):
        ax.plot(x, c, lw=0.8, alpha=0.6, label=labels[i] if len(runs) > 1 else None)
    if len(runs) > 1:
        grid = np.linspace(max(x[0] for x in xs), min(x[-1] for x in xs), 200)
        on_grid = np.stack([np.interp(grid, x, c) for x, c in zip(xs, curves)])  # (seeds, 200)
        ax.fill_between(grid, on_grid.min(0), on_grid.max(0), alpha=0.2, label="min-max of seeds")
        ax.plot(grid, on_grid.mean(0), color="k", lw=2, label=f"mean of {len(runs)} seeds")
    # A game ends at 21: the winner has 21, so an agent that plays even scores about 19-21
    # a game, won or lost (10.5 would be a game lost 10-21, not half of its points).
    ax.axhline(21, color="tab:green", ls=":", lw=1, label="21: the game won")
    ax.set_ylabel(f"points won per game\n(moving average of {window} games)")
    ax.set_ylim(0, 22)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1))
    if title:
        ax.set_title(title, fontsize=10)
    return ax


def save_points_curve(won, path, *, lengths=None, window: int = 10, dpi: int = 100) -> str:
    """Write :func:`plot_points_per_game` of one run's points per game as a PNG; returns path."""
    ax = plot_points_per_game([won], None if lengths is None else [lengths], window=window,
                              title="REINFORCE on Pong-v0: points won per game")  # fmt: skip
    return save_figure(ax, path, dpi=dpi)


def pong_weight_images(agent, *, n: int = 32, ax=None):
    """The first ``n`` hidden units' weight vectors W1[:, j] as frames (H, W)."""
    W1 = agent.policy.parameters()[next(iter(agent.policy.parameters()))]  # (n_pixels, hidden)
    n = min(check_int("n", n, low=1), W1.shape[1])
    return weight_images(
        W1[:, :n], image_shape=agent.obs_shape, n_cols=8, ax=ax,
        title=f"First-layer weights of {n} of the {W1.shape[1]} hidden units",
    )  # fmt: skip


def plot_rally(frames, p_up, *, n: int = 8, title=None):
    """A strip of ``n`` frames from a rally with P(up) of each, and P(up) along the rally.

    Parameters
    ----------
    frames : ndarray of shape (T, H, W) or (T, H, W, 3)
        What the agent saw (or the rendered frames).
    p_up : ndarray of shape (T,)
        pi(up | s_t) at each step.
    n : int
        Frames in the strip.

    Returns
    -------
    matplotlib Figure
    """
    frames, p_up = np.asarray(frames), np.asarray(p_up, dtype=np.float64)
    if len(frames) != len(p_up) or len(frames) == 0:
        raise ValueError(
            f"frames and p_up: expected the same length >= 1, got {len(frames)} and {len(p_up)}"
        )
    n = min(check_int("n", n, low=1), len(frames))
    picks = np.linspace(0, len(frames) - 1, n).astype(int)
    fig = plt.figure(figsize=(1.3 * n, 3.6))
    grid = fig.add_gridspec(2, n, height_ratios=[1, 1.1])
    for k, t in enumerate(picks):
        ax = fig.add_subplot(grid[0, k])
        ax.imshow(frames[t], cmap="gray" if frames.ndim == 3 else None, interpolation="nearest")
        ax.set_title(f"t={t}\nP(up)={p_up[t]:.2f}", fontsize=7)
        ax.axis("off")
    ax = fig.add_subplot(grid[1, :])
    ax.plot(p_up, lw=1)
    ax.plot(picks, p_up[picks], "o", ms=3)
    ax.set_xlabel("step of the rally")
    ax.set_ylabel("P(up)")
    ax.set_ylim(0, 1)
    if title:
        fig.suptitle(title, fontsize=10)
    return fig
