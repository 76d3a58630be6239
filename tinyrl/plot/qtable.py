"""What Q-learning learned next to what value iteration computes, on one grid world.

Q-learning never sees the model, yet with enough exploration its table converges to Q*
("Q-learning, like value iteration, also converges to the optimal values, even if we don't
act optimally", GameDev Academy). The figure puts the two side by side: on the left
max_a Q(s, a) with the arrows of argmax_a Q(s, a) from the agent's table, on the right V*
and the optimal policy from :func:`tinyrl.mdp.value_iteration`. Cells where the two greedy
actions differ are outlined on the left.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from tinyrl.plot.grid import plot_values

__all__ = ["plot_q_vs_value_iteration"]


def plot_q_vs_value_iteration(
    world,
    Q,
    solution=None,
    *,
    gamma: float = 1.0,
    fig=None,
    decimals: int = 2,
    titles=("Q-learning", "value iteration"),
):
    """Greedy policy and max-Q of a learned table beside value iteration's V* and policy.

    Parameters
    ----------
    world : GridWorld (or an env wrapping one)
    Q : ndarray of shape (n_states, n_actions), or an agent with a ``Q`` table
    solution : tinyrl.mdp.Solution, optional
        Value iteration's result; computed from ``world.mdp()`` with ``gamma`` if omitted.
    gamma : float
        Discount for value iteration when ``solution`` is omitted.
    fig : matplotlib Figure, optional
    decimals : int
    titles : (str, str)

    Returns
    -------
    matplotlib Figure
        Its ``mismatches`` attribute holds the states (ndarray of int) whose greedy actions
        differ, terminal states excluded.
    """
    unwrapped = getattr(world, "unwrapped", world)
    Q = np.asarray(getattr(Q, "Q", Q), dtype=np.float64)
    n_states = len(unwrapped.state_cells)
    if Q.ndim != 2 or Q.shape[0] != n_states:
        raise ValueError(f"Q: expected shape ({n_states}, n_actions) for this world, got {Q.shape}")
    if solution is None:
        from tinyrl.mdp import value_iteration

        solution = value_iteration(unwrapped.mdp(), gamma=gamma)
    live = ~np.asarray(unwrapped.terminal)
    policy = Q.argmax(axis=1)  # (n_states,)
    mismatches = np.flatnonzero(live & (policy != solution.policy))
    fig = plt.figure(figsize=(10, 3.8)) if fig is None else fig
    left, right = fig.subplots(1, 2)
    plot_values(
        world,
        Q.max(axis=1),
        policy,
        ax=left,
        decimals=decimals,
        title=f"{titles[0]}: max_a Q(s, a), argmax_a Q(s, a)",
    )
    plot_values(
        world,
        solution.V,
        solution.policy,
        ax=right,
        decimals=decimals,
        title=f"{titles[1]}: V*(s), optimal policy",
    )
    for row, col in np.asarray(unwrapped.state_cells)[mismatches]:
        left.add_patch(
            plt.Rectangle((col - 0.5, row - 0.5), 1, 1, fill=False, edgecolor="red", linewidth=2.5)
        )
    if mismatches.size:
        left.set_xlabel(f"red: {mismatches.size} cell(s) where the greedy actions differ")
    fig.tight_layout()
    fig.mismatches = mismatches
    return fig
