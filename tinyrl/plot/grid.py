"""Grid-world figures: values with policy arrows, residuals per iteration, the 4x3 panel.

Every function takes an optional matplotlib ``ax`` (or ``fig``) to draw into and returns it.
A "world" is a :class:`tinyrl.envs.GridWorld` (or an env wrapping one): its ``shape``,
``state_cells`` (S, 2) as (row, col), ``terminal`` (S,) and ``grid`` map (walls, exit rewards).
"""

import matplotlib.pyplot as plt
import numpy as np

__all__ = ["plot_values", "plot_residuals", "plot_policy_panel"]

ARROWS = np.array([[0, -1], [1, 0], [0, 1], [-1, 0]])  # (dx, drow) of up, right, down, left
WALL, CLIFF, EXIT_COLOURS = "0.55", "0.25", {1: "#2e9e4f", -1: "#d0413b", 0: "#4a78b5"}
MAX_ANNOTATED_CELLS = 400  # above this, numbers and arrows would be unreadable: image only


def _geometry(world):
    """(shape, cells (S, 2), terminal (S,), walls and cliffs (rows, cols), exit reward (S,))."""
    world = getattr(world, "unwrapped", world)
    cells = np.asarray(world.state_cells)
    grid = world.grid
    cliffs = np.asarray(getattr(grid, "is_cliff", np.zeros(world.shape, dtype=bool)))
    exits = np.asarray(grid.exit_reward)[cells[:, 0], cells[:, 1]]
    terminal, walls = np.asarray(world.terminal), np.asarray(grid.is_wall)
    return tuple(world.shape), cells, terminal, walls, cliffs, exits


def plot_values(
    world, V, policy=None, *, ax=None, decimals=2, cmap="RdYlGn", title=None, show_values=True
):
    """Draw state values on a grid world, with the policy's arrows.

    Walls are grey, cliff cells dark grey; terminal cells are coloured by their exit reward
    (green positive, red negative) and labelled with it; other cells are coloured by value (a
    colour map centred on 0) and show the value and an arrow for ``policy``.

    Parameters
    ----------
    world : GridWorld
    V : array_like of shape (S,)
        One value per state, e.g. ``value_iteration(mdp).V``.
    policy : int array_like of shape (S,), optional
        Actions 0 = up, 1 = right, 2 = down, 3 = left.
    ax : matplotlib Axes, optional
    decimals : int, default 2
    cmap : str, default "RdYlGn"
    title : str, optional
    show_values : bool, default True
        False draws arrows only (a policy map).

    Returns
    -------
    matplotlib Axes
    """
    shape, cells, terminal, walls, cliffs, exits = _geometry(world)
    V = np.asarray(V, dtype=np.float64)
    if V.shape != (len(cells),):
        raise ValueError(f"V: expected shape ({len(cells)},) for this world, got {V.shape}")
    ax = plt.gca() if ax is None else ax
    image = np.full(shape, np.nan)
    live = ~terminal
    image[cells[live, 0], cells[live, 1]] = V[live]
    scale = np.nanmax(np.abs(image)) if live.any() and np.isfinite(image).any() else 1.0
    colours = plt.get_cmap(cmap).with_extremes(bad="white")
    ax.imshow(
        image if show_values else 0.0 * image,
        cmap=colours,
        vmin=-scale or -1,
        vmax=scale or 1,
        alpha=0.85 if show_values else 0.15,
    )
    for mask, colour in ((walls, WALL), (cliffs, CLIFF)):
        for row, col in np.argwhere(mask):
            ax.add_patch(plt.Rectangle((col - 0.5, row - 0.5), 1, 1, color=colour))
    for (row, col), exit_reward in zip(cells[terminal], exits[terminal]):
        colour = EXIT_COLOURS[int(np.sign(exit_reward))]
        ax.add_patch(plt.Rectangle((col - 0.5, row - 0.5), 1, 1, color=colour))
        ax.text(
            col,
            row,
            f"{exit_reward:+g}" if exit_reward else "goal",
            ha="center",
            va="center",
            color="white",
            fontsize=12,
            fontweight="bold",
        )
    if len(cells) <= MAX_ANNOTATED_CELLS:
        _annotate(
            ax,
            cells[live],
            V[live],
            None if policy is None else np.asarray(policy)[live],
            decimals,
            show_values,
        )
    ax.set_xticks(np.arange(shape[1] + 1) - 0.5, minor=True)
    ax.set_yticks(np.arange(shape[0] + 1) - 0.5, minor=True)
    ax.grid(which="minor", color="white", linewidth=2)
    ax.tick_params(which="both", length=0, labelbottom=False, labelleft=False)
    if title:
        ax.set_title(title)
    return ax


def _annotate(ax, cells, values, actions, decimals, show_values):
    """Write each value in its cell and draw the policy's arrow above it."""
    lift = 0.18 if show_values else 0.0  # arrow above the number when both are shown
    if show_values:
        for (row, col), v in zip(cells, values):
            ax.text(col, row + 0.25, f"{v:.{decimals}f}", ha="center", va="center", fontsize=9)
    if actions is not None:
        d = ARROWS[actions]  # (n, 2)
        ax.quiver(
            cells[:, 1],
            cells[:, 0] - lift,
            d[:, 0],
            d[:, 1],
            angles="xy",
            scale_units="xy",
            scale=2.2,
            pivot="middle",
            width=0.012,
            color="black",
        )


def plot_residuals(residuals, *, ax=None, tol=None, label=None, ylabel="residual"):
    """The stopping rule's residual per iteration, on a log scale.

    Parameters
    ----------
    residuals : Solution, array_like of shape (iterations,), or dict of label -> either
        E.g. ``value_iteration(mdp)`` or ``{"synchronous": sol1, "in place": sol2}``.
    ax : matplotlib Axes, optional
    tol : float, optional
        Draws the tolerance as a dashed line.
    label : str, optional
        Legend entry for a single curve.
    ylabel : str, default "residual"

    Returns
    -------
    matplotlib Axes
    """
    ax = plt.gca() if ax is None else ax
    curves = residuals if isinstance(residuals, dict) else {label: residuals}
    for name, curve in curves.items():
        values = np.asarray(getattr(curve, "residuals", curve), dtype=np.float64)
        ax.semilogy(np.arange(1, len(values) + 1), np.maximum(values, 1e-300), label=name)
    if tol is not None:
        ax.axhline(tol, color="0.4", linestyle="--", linewidth=1, label=f"tol = {tol:g}")
    ax.set_xlabel("iteration")
    ax.set_ylabel(ylabel)
    if any(name is not None for name in curves) or tol is not None:
        ax.legend()
    return ax


def plot_policy_panel(
    living_rewards=(-2.0, -0.1, -0.04, 0.01), *, layout="4x3", gamma=1.0, fig=None
):
    """The lecture's 2x2 panel: optimal policies of the 4x3 room for four living rewards.

    Each panel is solved by value iteration; a panel whose values diverge (gamma = 1 with a
    positive living reward) shows the greedy policy at the moment divergence was proved
    ("never leave") and says so in its title.

    Parameters
    ----------
    living_rewards : sequence of 4 floats, default the lecture's (-2, -0.1, -0.04, +0.01)
    layout : str, default "4x3"
    gamma : float, default 1.0
    fig : matplotlib Figure, optional

    Returns
    -------
    matplotlib Figure
    """
    from tinyrl.envs import make
    from tinyrl.mdp import value_iteration

    if len(living_rewards) != 4:
        raise ValueError(
            f"living_rewards: expected 4 values for a 2x2 panel, got {len(living_rewards)}"
        )
    fig = plt.figure(figsize=(9, 6.5)) if fig is None else fig
    for i, reward in enumerate(living_rewards):
        world = make("GridWorld-v0", layout=layout, living_reward=reward).unwrapped
        sol = value_iteration(world.mdp(), gamma=gamma)
        note = "values diverge: never leave" if sol.diverged else "optimal policy"
        plot_values(
            world,
            sol.V,
            sol.policy,
            ax=fig.add_subplot(2, 2, i + 1),
            show_values=not sol.diverged,
            title=f"living reward {reward:+g}: {note}",
        )
    fig.tight_layout()
    return fig
