# ---
# jupyter:
#   jupytext:
#     formats: ipynb,py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#       format_version: '1.3'
#       jupytext_version: 1.19.8
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # 4. Markov decision processes: the robot in a room
#
# An agent acts, the environment answers with a new state and a reward. When the next state
# depends only on the current state and action, this is a **Markov decision process**
# (MDP): states $S$, actions $A$, transitions $T(s, a, s')$ and rewards $R(s, a, s')$. When
# $T$ and $R$ are known we can compute the best behaviour exactly; this notebook does it for
# the lecture's "robot in a room" (MIT 6.S094, lecture 1, 26:53-31:19) with value iteration
# and policy iteration (GameDev Academy's RL overview; "Reinforcement learning from zero to
# deep").
#
# Code: `tinyrl/envs/gridworld.py` (the room and its model), `tinyrl/mdp/model.py`
# (`TabularMDP`), `tinyrl/mdp/bellman.py`, `tinyrl/mdp/value_iteration.py`,
# `tinyrl/mdp/policy_iteration.py`, `tinyrl/mdp/regimes.py`, `tinyrl/plot/grid.py`.

# %%
import os

FAST = os.environ.get("TINYRL_FAST") == "1"  # set by the test suite (nothing here is slow)

import matplotlib.pyplot as plt
import numpy as np

from tinyrl.envs import make
from tinyrl.mdp import (
    bellman_backup,
    policy_evaluation,
    policy_iteration,
    policy_regimes,
    value_iteration,
)
from tinyrl.plot import plot_policy_panel, plot_residuals, plot_values

# %% [markdown]
# ## The room
#
# "You start at the bottom left. Your goal is to get to the top right." The actions are up,
# right, down and left, but the world is stochastic: the robot moves the way it chose 80% of
# the time and slips to either side 10% of the time each (bumping into a wall or the edge
# means staying put). The top-right cell gives +1 and ends the episode, the cell below it
# gives -1 and ends it, and every step costs 0.04 (a **living reward** of -0.04). The grey
# cell is a wall. In the text map below, `A` is the agent, `#` the wall.

# %%
env = make("GridWorld-v0", layout="4x3", render_mode="ansi")
room = env.unwrapped
obs, info = env.reset(seed=0)
print(env.render())
print("states:", room.mdp().n_states, "(the 12 cells minus the wall); actions:", room.action_labels)
print("the agent starts in state", obs, "= cell (row, col)", room.cell_of(obs))

# %% [markdown]
# The model as arrays: `room.mdp()` returns a `TabularMDP` with transitions
# $T$ of shape (S, A, S) and rewards $R(s, a, s')$ of the same shape (the living reward, plus
# the exit reward when $s'$ is one of the two exits). Going *up* from the start:

# %%
mdp = room.mdp()
print(
    "T:",
    mdp.transitions.shape,
    " R:",
    mdp.rewards.shape,
    " terminal states:",
    np.flatnonzero(mdp.terminal),
)
up = room.action_labels.index("up")
for s_next in np.flatnonzero(mdp.transitions[obs, up]):
    print(
        f"  to cell {room.cell_of(s_next)} with probability {mdp.transitions[obs, up, s_next]:.1f}, "
        f"reward {mdp.rewards[obs, up, s_next]:+.2f}"
    )

# %% [markdown]
# ## Is the shortest path a solution?
#
# Up, up, right, right, right reaches +1 in five steps, *if* the world is deterministic.
# Here each step goes as planned only with probability 0.8, so the five-step plan works
# with probability $0.8^5 \approx 0.33$; the other times the robot is somewhere else and
# needs a plan for *every* state: a **policy** $\pi(s)$. Which policy is best?

# %% [markdown]
# ## The Bellman equation and value iteration
#
# The value $V^*(s)$ of a state is the expected (discounted) sum of rewards from $s$ when
# acting optimally. It satisfies the **Bellman equation**
#
# $$V^*(s) = \max_a \sum_{s'} T(s, a, s') \left[ R(s, a, s') + \gamma V^*(s') \right]$$
#
# **Value iteration** turns the equation into an update: start from $V_0 = 0$ and apply
# $V_{k+1}(s) = \max_a \sum_{s'} T(s, a, s') [R(s, a, s') + \gamma V_k(s')]$ to all states at
# once (one *sweep*, `bellman_backup`), until the values stop changing. The lecture's room has
# $\gamma = 1$: no discounting, the episode ends at an exit anyway.

# %%
V = np.zeros(mdp.n_states)
print("V_0:", V)
V = bellman_backup(mdp, V, gamma=1.0)
print("V_1:", V.round(3), " (one step: the living reward, or an exit's reward next to it)")

sweeps = (0, 1, 2, 3, 5, 10, 20)
fig, axes = plt.subplots(2, 4, figsize=(12, 6.2))
for ax, k in zip(axes.flat, sweeps):
    V_k = value_iteration(mdp, gamma=1.0, max_iterations=k).V if k else np.zeros(mdp.n_states)
    plot_values(room, V_k, ax=ax, title=f"$V_{{{k}}}$")
axes.flat[-1].axis("off")  # 7 sweeps in a 2 x 4 grid
fig.suptitle("Value iteration, sweep by sweep: value flows back from the exits")
fig.tight_layout()
plt.show()

# %% [markdown]
# **What you should see:** after one sweep only the cell next to the +1 knows about it
# ($0.76 = 0.8 \cdot 1 - 0.04$); the cells next to the -1 simply step away from it and keep
# -0.04. Each sweep carries the information one step further back: the start cell (bottom
# left) is still -0.12 after 3 sweeps, then 0.16 after 5, 0.68 after 10 and 0.71 after 20,
# when the values hardly change any more.

# %%
solution = value_iteration(mdp, gamma=1.0, tol=1e-8)
print(solution.message)
print(f"{solution.iterations} sweeps, converged: {solution.converged}")
fig, axes = plt.subplots(1, 2, figsize=(11, 3.4))
plot_residuals(solution, ax=axes[0], tol=1e-8, label="max_s |V_k(s) - V_{k-1}(s)|")
axes[0].set_title("Convergence of value iteration")
plot_values(
    room,
    solution.V,
    solution.policy,
    ax=axes[1],
    decimals=3,
    title="$V^*$ and the greedy policy (R = -0.04)",
)
plt.show()

# %% [markdown]
# **What you should see:** on the left, the largest change per sweep falls from about 1,
# unevenly for the first 15 sweeps and then geometrically (a straight line on the log
# scale), until it passes the tolerance of 1e-8 at sweep 34. On the right, the values
# of Russell & Norvig's Fig. 17.3 (0.812, 0.868, 0.918 along the top row, 0.705 at the
# start) and the optimal policy. Note the bottom-right cell (0.388): it points *left*,
# the long way round, rather than up past the -1, where a 10% slip would cost 1.

# %% [markdown]
# ## Policy extraction
#
# Values are not yet actions. The policy is read off by one more look-ahead:
#
# $$\pi^*(s) = \arg\max_a \sum_{s'} T(s, a, s') \left[ R(s, a, s') + \gamma V^*(s') \right] = \arg\max_a Q^*(s, a)$$
#
# `solution.Q` holds $Q^*(s, a)$ and `solution.policy` its argmax (`tinyrl.mdp.greedy_policy`).

# %%
start = obs
for a, label in enumerate(room.action_labels):
    print(f"Q*(start, {label:5s}) = {solution.Q[start, a]:+.4f}")
print("best action at the start:", room.action_labels[solution.policy[start]])

# %% [markdown]
# ## Policy iteration
#
# The other exact method alternates two steps: **evaluate** the current policy
# ($V^{\pi}$ solves the linear system $V = R_\pi + \gamma T_\pi V$, `policy_evaluation`),
# then **improve** it greedily, $\pi_{t+1}(s) = \arg\max_a \sum_{s'} T(s,a,s')[R + \gamma V^{\pi_t}(s')]$.
# It stops when no action changes, usually after a handful of steps.

# %%
pi_solution = policy_iteration(mdp, gamma=1.0)
print(
    f"policy iteration: {pi_solution.iterations} improvement steps; "
    f"actions changed per step: {pi_solution.residuals.tolist()}"
)
print("same policy as value iteration:", np.array_equal(pi_solution.policy, solution.policy))
print("largest value difference:", np.abs(pi_solution.V - solution.V).max())
# The other five-step route: right along the bottom, then up past the -1.
bottom_route = solution.policy.copy()
right = room.action_labels.index("right")
for cell, action in (((2, 0), right), ((2, 1), right), ((2, 2), up), ((1, 2), up), ((0, 2), right)):
    bottom_route[room.state_of(cell)] = action
V_route = policy_evaluation(mdp, bottom_route, gamma=1.0).V
print(
    f"value of the start: {V_route[start]:.3f} via the bottom route, "
    f"{solution.V[start]:.3f} with the optimal policy (up the left side)"
)

# %% [markdown]
# ## How the living reward shapes the policy
#
# The lecture's four panels: the same room with a living reward of -2, -0.1, -0.04 and
# +0.01 per step (`plot_policy_panel`).

# %%
plot_policy_panel((-2.0, -0.1, -0.04, 0.01))
plt.show()

# %% [markdown]
# **What you should see:**
# - **-2**: every step hurts more than the -1 exit, so the robot takes the nearest exit,
#   even the -1 ("I'll walk through a -1 if I have to"): the whole bottom row and the cell
#   left of the -1 head straight into it.
# - **-0.1**: it heads for +1 by the short way, taking a small risk next to the -1 (the
#   middle of the bottom row goes right, then up past the -1).
# - **-0.04**: a longer, safer detour around the -1 (the policy above): the bottom row
#   goes left, back to the start column.
# - **+0.01**: living is rewarding, so it never leaves: it avoids both exits forever. With
#   $\gamma = 1$ the values grow without bound; value iteration detects this and says so
#   in the panel's title.
#
# Where exactly does the policy change? `policy_regimes` finds every change point by
# bisection on the living reward:

# %%
regimes = policy_regimes(
    lambda r: make("GridWorld-v0", layout="4x3", living_reward=r).unwrapped.mdp(), -2.0, 0.05
)
arrows = np.array(room.action_arrows)
for regime in regimes:
    shown = (
        "values diverge"
        if regime.diverged
        else "".join(
            arrows[regime.policy[s]] if not mdp.terminal[s] else "." for s in range(mdp.n_states)
        )
    )
    print(f"living reward in [{regime.low:+.4f}, {regime.high:+.4f}]: {shown}")

# %% [markdown]
# (Each line lists the action of the states in order: top row, middle row, bottom row,
# exits as dots.) Between -2 and 0 there are nine policies, not the lecture's four: the
# policy does not jump from "short way" to "detour" everywhere at once but cell by cell
# (e.g. the bottom-right cell stops heading up past the -1 at about -0.45, the cell next to
# the start turns back towards it at about -0.085). From 0 upwards the values diverge.
#
# **Exercise 41** (`exercises/41_policy_regimes.ipynb`, graded like the others with
# `tinyrl grade`) turns this around, after Berkeley CS188: you pick the living reward, the
# discount and the noise that make an agent cross a narrow bridge, take a close or a distant
# exit by the risky or the safe path, or never leave; the grader solves the grid your numbers
# define and checks the path its optimal policy takes.

# %% [markdown]
# ## The effect of the discount
#
# With $\gamma < 1$ a reward $k$ steps ahead counts $\gamma^k$: the future matters less, and
# the world's stochasticity makes long detours less attractive. Same room, living reward
# -0.04, three discounts; and the +0.01 room, which *has* values once $\gamma < 1$.

# %%
fig, axes = plt.subplots(2, 2, figsize=(9, 6.4))
axes = axes.ravel()
for ax, gamma in zip(axes, (1.0, 0.9, 0.5)):
    sol = value_iteration(mdp, gamma=gamma)
    plot_values(room, sol.V, sol.policy, ax=ax, title=f"R = -0.04, $\\gamma$ = {gamma}")
happy = make("GridWorld-v0", layout="4x3", living_reward=0.01).unwrapped
sol = value_iteration(happy.mdp(), gamma=0.9)
plot_values(happy, sol.V, sol.policy, ax=axes[3], title="R = +0.01, $\\gamma$ = 0.9")
plt.show()

# %% [markdown]
# **What you should see:** as $\gamma$ falls, all values shrink (a +1 that is far away counts
# less: the start is worth 0.71, 0.35 and -0.05) and the policy changes: at $\gamma = 0.9$
# the second cell of the bottom row goes right and up past the -1 instead of back to the
# start column, since a long safe path is worth less when the future is discounted; at
# $\gamma = 0.5$ the bottom-right cell just bumps into the wall ("down") rather than go
# anywhere near the -1. In the +0.01 room, $\gamma = 0.9$ makes living forever
# worth at most $0.01 / (1 - 0.9) = 0.1$, less than the +1 exit, so the robot heads for +1
# again: discounting undoes "never leave".
#
# **Try it:** set `success_prob=1.0` (deterministic moves) in `make(...)`: what happens to the
# detour?
