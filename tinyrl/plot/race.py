"""Figures of the racing comparison (:mod:`tinyrl.agents.race_study`): the thesis's three metrics.

- :func:`plot_lap_times`: mean lap time per kind, seen and unseen tracks, error bars one SD
  over the cars of a kind, the share of laps finished written above each bar;
- :func:`plot_throttle_per_lap`: the full / medium / low throttle shares of each lap, stacked,
  per kind (the thesis's 3-D graph flattened), over the finished laps of all cars;
- :func:`plot_crashes`: crashes per lap per kind, with one SD.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from tinyrl.plot.curves import save_figure

__all__ = ["plot_lap_times", "plot_throttle_per_lap", "plot_crashes", "save_study_figures"]

GROUPS = ("seen", "unseen")
COLOURS = {"full": "tab:green", "medium": "tab:orange", "low": "tab:red"}


def _bars(table, metric, ax, ylabel, title):
    """Grouped bars of ``metric`` per kind (seen, unseen), one SD as error bars."""
    kinds = list(dict.fromkeys(row["kind"] for row in table))
    x = np.arange(len(kinds))
    for j, group in enumerate(GROUPS):
        rows = {r["kind"]: r for r in table if r["tracks"] == group}
        mean = [rows[k][metric] if k in rows else np.nan for k in kinds]
        sd = np.nan_to_num([rows[k][f"{metric}_sd"] if k in rows else np.nan for k in kinds])
        bars = ax.bar(x + (j - 0.5) * 0.38, mean, 0.38, yerr=sd, capsize=4, label=f"{group}")
        for bar, k in zip(bars, kinds):
            done = rows[k]["finished"] if k in rows else 0.0
            height = bar.get_height() if np.isfinite(bar.get_height()) else 0.0
            ax.annotate(
                f"{done:.0%}",
                (bar.get_x() + bar.get_width() / 2, height),
                ha="center",
                va="bottom",
                fontsize=7,
                xytext=(0, 2),
                textcoords="offset points",
            )
    ax.set_xticks(x, kinds)
    ax.set(ylabel=ylabel, title=title, xlim=(-0.6, len(kinds) - 0.4))
    ax.legend(title="tracks")
    return ax


def plot_lap_times(table, ax=None):
    """Mean lap time (s) per kind; numbers above the bars: share of the laps finished."""
    ax = ax or plt.subplots(figsize=(6.5, 3.8))[1]
    return _bars(
        table,
        "lap_time",
        ax,
        "lap time (s), mean +- SD over cars",
        "Lap time (lower is better; % = laps finished)",
    )


def plot_crashes(table, ax=None):
    """Crashes per finished lap per kind (mean +- SD over the cars)."""
    ax = ax or plt.subplots(figsize=(6.5, 3.8))[1]
    return _bars(
        table,
        "crashes_per_lap",
        ax,
        "crashes per lap, mean +- SD over cars",
        "Crashes (lower is safer; % = laps finished)",
    )


def plot_throttle_per_lap(records, group="seen", axes=None):
    """Stacked full / medium / low throttle shares of each lap, one panel per kind, over the
    finished laps of ``group``'s tracks (all cars and scenarios of the kind)."""
    kinds = list(dict.fromkeys(r["kind"] for r in records))
    laps = max(r["lap"] for r in records)
    if axes is None:
        _, axes = plt.subplots(1, len(kinds), figsize=(2.6 * len(kinds), 3.2), sharey=True)
    for ax, kind in zip(np.atleast_1d(axes), kinds):
        bottom = np.zeros(laps)
        for name, colour in COLOURS.items():
            share = np.full(laps, np.nan)
            for lap in range(1, laps + 1):
                done = [
                    r[name]
                    for r in records
                    if (r["kind"], r["group"], r["lap"]) == (kind, group, lap) and r["finished"]
                ]
                share[lap - 1] = np.mean(done) if done else np.nan
            ax.bar(
                np.arange(1, laps + 1),
                np.nan_to_num(share),
                bottom=bottom,
                color=colour,
                label=f"{name} throttle",
            )
            bottom += np.nan_to_num(share)
        ax.set(title=f"{kind} ({group} tracks)", xlabel="lap", ylim=(0, 1.05))
        ax.set_xticks(range(1, laps + 1))
    np.atleast_1d(axes)[0].set_ylabel("share of the lap")
    np.atleast_1d(axes)[-1].legend(fontsize=7, loc="lower right")
    return axes


def save_study_figures(table, records, folder) -> list:
    """Write lap_times.png, crashes.png and throttle.png (seen tracks above, unseen below)."""
    paths = [
        save_figure(plot_lap_times(table), f"{folder}/lap_times.png"),
        save_figure(plot_crashes(table), f"{folder}/crashes.png"),
    ]
    kinds = len(dict.fromkeys(r["kind"] for r in records))
    _, axes = plt.subplots(2, kinds, figsize=(2.6 * kinds, 6), sharey=True, squeeze=False)
    for row, group in zip(axes, GROUPS):
        plot_throttle_per_lap(records, group, row)
    axes[0, 0].figure.tight_layout()
    paths.append(save_figure(axes[0, 0], f"{folder}/throttle.png"))
    return paths
