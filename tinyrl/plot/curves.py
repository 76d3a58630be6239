"""Learning curves: the return per episode, smoothed, with a band over seeds.

A single run of RL is noisy, so the course plots (1) a trailing moving average of the last
``window`` episodes and (2) when several seeds were run, their mean with a band: one standard
deviation either side (``band="std"``), the range from the worst to the best seed
(``band="minmax"``), or their median with the inter-quartile range (``band="iqr"``: half
of the seeds inside the band, robust to one seed that fails).

>>> moving_average(np.array([0.0, 2.0, 4.0, 6.0]), window=2)   # the first point averages itself
array([0., 1., 3., 5.])
"""

from __future__ import annotations

import os

import matplotlib.pyplot as plt
import numpy as np

from tinyrl._checks import check_choice, check_int

__all__ = [
    "moving_average",
    "stack_runs",
    "plot_learning_curves",
    "plot_training_run",
    "save_learning_curve",
]


def moving_average(x, window: int) -> np.ndarray:
    """Trailing mean of the last ``window`` values; the first ``window - 1`` average fewer.

    m[i] = mean(x[max(0, i - window + 1) : i + 1])

    Parameters
    ----------
    x : ndarray of shape (n,) or (runs, n)
        Averaged along the last axis.
    window : int >= 1

    Returns
    -------
    ndarray of the same shape as ``x``
    """
    window = check_int("window", window, low=1)
    x = np.asarray(x, dtype=np.float64)
    if x.ndim not in (1, 2):
        raise ValueError(f"x must have shape (n,) or (runs, n), got shape {x.shape}")
    csum = np.cumsum(x, axis=-1)  # (..., n)
    shifted = np.zeros_like(csum)
    shifted[..., window:] = csum[..., :-window]  # sum of everything before the window
    counts = np.minimum(np.arange(1, x.shape[-1] + 1), window)  # (n,)
    return (csum - shifted) / counts


def _series(run, metric: str) -> np.ndarray:
    """One run's per-episode values: a History's ``metric`` or a 1-D array."""
    values = run
    if hasattr(run, "returns"):  # a History: one of its fields, or one of the agent's scalars
        metrics = getattr(run, "metrics", {})
        values = metrics[metric] if metric in metrics else getattr(run, metric)
    values = np.asarray(values, dtype=np.float64)
    if values.ndim != 1:
        raise ValueError(
            f"each run must be a History or an array of shape (episodes,), got shape {values.shape}"
        )
    return values


def stack_runs(runs, metric: str = "returns") -> np.ndarray:
    """Per-episode values of several runs as one array, cut to the shortest run.

    Parameters
    ----------
    runs : History, ndarray of shape (episodes,) or (runs, episodes), or a list of those
    metric : str
        Which History field: ``"returns"``, ``"lengths"``, ``"epsilon"``, or an agent's
        scalar such as ``"td_error"`` or ``"loss"``.

    Returns
    -------
    ndarray of shape (runs, episodes)
    """
    if isinstance(runs, np.ndarray) and runs.ndim == 2:
        return runs.astype(np.float64)
    if hasattr(runs, "returns") or (isinstance(runs, np.ndarray) and runs.ndim == 1):
        runs = [runs]
    series = [_series(run, metric) for run in runs]
    if not series or min(len(s) for s in series) == 0:
        raise ValueError(
            f"runs must hold at least one episode of {metric!r}, got "
            f"{[len(s) for s in series]} episodes per run"
        )
    n = min(len(s) for s in series)
    return np.stack([s[:n] for s in series])  # (runs, n)


def _smoothed(group, metric: str, window: int, x: str):
    """(x values (n,), smoothed curves (runs, n), raw values (runs, n)) of one algorithm."""
    if x == "episode":
        values = stack_runs(group, metric)  # (runs, episodes)
        return np.arange(1, values.shape[1] + 1), moving_average(values, window), values
    runs = [group] if hasattr(group, "lengths") else list(group)
    if not runs or not all(hasattr(run, "lengths") for run in runs):
        raise ValueError(
            "x='steps' needs Histories (their lengths give the step of each "
            f"episode), got {type(group).__name__}"
        )
    steps = [np.cumsum(run.lengths) for run in runs]  # environment step at each episode's end
    curves = [moving_average(_series(run, metric), window) for run in runs]
    if len(runs) == 1:
        return steps[0], curves[0][None], _series(runs[0], metric)[None]
    # seeds end their episodes at different steps: compare them on one grid of steps
    grid = np.linspace(max(s[0] for s in steps), min(s[-1] for s in steps), 200)  # (200,)
    return grid, np.stack([np.interp(grid, s, c) for s, c in zip(steps, curves)]), None


def plot_learning_curves(
    runs,
    *,
    window: int = 100,
    metric: str = "returns",
    band: str = "std",
    x: str = "episode",
    ax=None,
    title: str | None = None,
    show_raw: bool = True,
):
    """Smoothed learning curves, one line per algorithm, each with a band over its seeds.

    Parameters
    ----------
    runs : dict of label to runs, or runs
        Runs of one algorithm (see :func:`stack_runs`: a History, a list of Histories from
        different seeds, or arrays). A dict draws one curve per label.
    window : int
        Episodes in the moving average.
    metric : str
        What to plot (:func:`stack_runs`).
    band : {"std", "minmax", "iqr", None}
        Mean +- one standard deviation over seeds, the min-max range, the median with the
        25th to 75th percentiles, or no band (the line: the median for "iqr", else the mean).
    x : {"episode", "steps"}
        The horizontal axis: episode number, or environment steps so far (Histories only;
        several seeds are interpolated onto a common grid of steps).
    ax : matplotlib Axes, optional
    title : str, optional
    show_raw : bool
        With a single run, also draw the unsmoothed values faintly.

    Returns
    -------
    matplotlib Axes
    """
    check_choice("band", band, ("std", "minmax", "iqr", None))
    check_choice("x", x, ("episode", "steps"))
    groups = runs if isinstance(runs, dict) else {None: runs}
    if ax is None:
        _, ax = plt.subplots(figsize=(7, 4))
    for label, group in groups.items():
        xs, smooth, raw = _smoothed(group, metric, window, x)
        mean = np.median(smooth, axis=0) if band == "iqr" else smooth.mean(axis=0)
        seeds = smooth.shape[0]
        text = label if seeds == 1 or label is None else f"{label} ({seeds} seeds)"
        (line,) = ax.plot(xs, mean, label=text)
        if seeds == 1 and show_raw:
            ax.plot(xs, raw[0], color=line.get_color(), alpha=0.2, linewidth=0.8)
        if seeds > 1 and band is not None:
            if band == "std":
                low, high = mean - smooth.std(axis=0), mean + smooth.std(axis=0)
            elif band == "iqr":
                low, high = np.percentile(smooth, [25, 75], axis=0)
            else:
                low, high = smooth.min(axis=0), smooth.max(axis=0)
            ax.fill_between(xs, low, high, color=line.get_color(), alpha=0.25, linewidth=0)
    ax.set_xlabel("episode" if x == "episode" else "environment steps")
    ax.set_ylabel(f"{metric.replace('_', ' ')} (moving average of {window} episodes)")
    if title:
        ax.set_title(title)
    if any(label is not None for label in groups):
        ax.legend()
    ax.grid(alpha=0.3)
    return ax


def plot_training_run(
    history, *, window: int = 20, eval_episodes: int = 10, title: str | None = None, ax=None
):
    """One run's training returns beside its greedy evaluations (the figure of ``tinyrl train``).

    The moving average of the training episodes' returns (exploring: epsilon-greedy or sampled
    actions, so below what the policy can do), and each periodic greedy evaluation as a
    point at the episode it followed.

    Parameters
    ----------
    history : History
        From :func:`tinyrl.agents.train` with ``eval_every`` set (``returns``, ``lengths``,
        ``eval_steps`` and ``eval_returns``; the evaluations may be empty).
    window : int
        Training episodes in the moving average.
    eval_episodes : int
        Episodes per evaluation, for the legend.
    title : str, optional
    ax : matplotlib Axes, optional

    Returns
    -------
    matplotlib Axes
    """
    window = check_int("window", window, low=1)
    eval_episodes = check_int("eval_episodes", eval_episodes, low=1)
    ax = plot_learning_curves(
        {"training episodes (exploring)": history}, window=window, title=title, ax=ax
    )
    # the episode after which each evaluation ran: the first whose end reaches its step
    if len(history.eval_steps):  # no evaluations: no empty legend entry
        episode = np.searchsorted(np.cumsum(history.lengths), history.eval_steps) + 1  # (evals,)
        ax.plot(
            episode,
            history.eval_returns,
            "o-",
            markersize=3,
            label=f"greedy evaluation ({eval_episodes} episodes)",
        )
    ax.set_ylabel(f"return (training: moving average of {window} episodes)")
    ax.legend()
    return ax


def save_learning_curve(history, path, *, dpi: int = 100, **kwargs) -> str:
    """Write :func:`plot_training_run`'s figure of ``history`` as a PNG, and close it.

    Parameters
    ----------
    history : History
    path : str or os.PathLike
        Where to write the PNG; its folder must exist.
    dpi : int
    **kwargs
        ``window``, ``eval_episodes``, ``title`` of :func:`plot_training_run`.

    Returns
    -------
    str
        ``path``, as a string.
    """
    return save_figure(plot_training_run(history, **kwargs), path, dpi=dpi)


def save_figure(ax, path, *, dpi: int = 100) -> str:
    """Write the figure of ``ax`` to ``path`` as a PNG and close it; returns ``path``."""
    path = os.fspath(path)
    try:
        ax.figure.savefig(path, dpi=dpi, bbox_inches="tight")
    finally:
        plt.close(ax.figure)
    return path
