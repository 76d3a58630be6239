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
# # 5. Q-learning
#
# Value iteration needs the model $T(s, a, s')$. **Q-learning** does without it: the agent
# acts, observes a transition $(s, a, r, s')$ and improves its estimate of the action value
# (MIT 6.S094, lecture 1, 31:19-38:03):
#
# $$Q(s, a) \leftarrow Q(s, a) + \alpha \left[ r + \gamma \max_{a'} Q(s', a') - Q(s, a) \right]$$
#
# The bracket is the **TD error** (temporal difference: what it got, $r + \gamma \max_{a'}
# Q(s', a')$, minus what it expected); $\alpha \in [0, 1]$ is the learning rate ("when alpha
# is 0 you never change your worldview, when alpha is 1 you change it every time"). If
# $s'$ is terminal there is nothing to bootstrap from and the target is just $r$. To act
# it uses **$\epsilon$-greedy**: a random action with probability $\epsilon$, otherwise
# $\arg\max_a Q(s, a)$, with $\epsilon$ going down from 1 towards 0 as it learns.
#
# Code: `tinyrl/agents/tabular.py` (`QLearning`, the update in `TabularAgent.observe`),
# `tinyrl/agents/exploration.py`, `tinyrl/agents/schedules.py`, `tinyrl/agents/training.py`
# (the agent-environment loop `train`), `tinyrl/envs/observation_wrappers.py`
# (`DiscretizeObservation`), `tinyrl/plot/curves.py`, `tinyrl/plot/animation.py`.

# %%
import math
import os

FAST = os.environ.get("TINYRL_FAST") == "1"  # set by the test suite: smaller budgets

import matplotlib.pyplot as plt
import numpy as np

from tinyrl.agents import (
    Boltzmann,
    Constant,
    EpsilonGreedy,
    Linear,
    LogDecay,
    Polynomial,
    QLearning,
    evaluate,
    train,
)
from tinyrl.envs import DiscretizeObservation, make
from tinyrl.mdp import value_iteration
from tinyrl.plot import (
    frame_strip,
    plot_learning_curves,
    plot_q_vs_value_iteration,
    record_episode,
    show_animation,
)

# %% [markdown]
# ## Q-learning in the robot's room
#
# The 4x3 room of notebook 4, but now the agent does not get `room.mdp()`: it only gets to
# `reset` and `step`. It explores a lot ($\epsilon = 0.5$: Q-learning is *off-policy*, it
# learns the greedy policy's values while behaving half at random), and each $Q(s, a)$ gets
# its own decaying learning rate $\alpha_n = 1 / n^{0.8}$ after $n$ updates, the kind of
# schedule under which Q-learning provably converges to $Q^*$.

# %%
room_env = make("GridWorld-v0", layout="4x3")
room = room_env.unwrapped
optimal = value_iteration(room.mdp(), gamma=1.0)  # the answer, for comparison only
agent = QLearning(
    room_env.observation_space,
    room_env.action_space,
    alpha=Polynomial(power=0.8),
    decay_per="visit",
    epsilon=0.5,
    gamma=1.0,
    seed=0,
)
history = train(room_env, agent, total_steps=20_000 if FAST else 200_000, seed=0)
print(history)
fig = plot_q_vs_value_iteration(room, agent, optimal)
plt.show()
print("cells where the greedy actions differ:", [room.cell_of(s) for s in fig.mismatches])

# %% [markdown]
# **What you should see:** the learned $\max_a Q(s, a)$ close to value iteration's $V^*$
# (within a few hundredths) and the same arrows in every cell, learned purely from about
# 15,000 episodes of experience. (With the short FAST budget a cell or two may still
# differ.)

# %% [markdown]
# ## Exploration: $\epsilon$-greedy versus Boltzmann
#
# $\epsilon$-greedy explores blindly: the random action is uniform, the second-best action
# no likelier than the worst. **Boltzmann** (softmax) exploration picks
# $P(a \mid s) = e^{Q(s,a)/k} / \sum_j e^{Q(s,a_j)/k}$: random when the temperature $k$ is
# large, greedy as $k \to 0$, and in between it prefers better actions. For one state's
# $Q$ values:

# %%
q = np.array([0.70, 0.63, 0.66, 0.67])  # Q*(start, .) from notebook 4
for strategy in (
    EpsilonGreedy(0.1),
    EpsilonGreedy(0.5),
    Boltzmann(0.01),
    Boltzmann(0.05),
    Boltzmann(1.0),
):
    print(f"{strategy!r:35s} P(up, right, down, left) = {strategy.probabilities(q).round(3)}")

# %% [markdown]
# The online return (what the agent earns *while* learning) of both, 3 seeds each, on the
# room with a constant $\alpha = 0.1$:

# %%
seeds = (0, 1) if FAST else (0, 1, 2)
episodes = 200 if FAST else 1000
strategies = {
    "epsilon-greedy, epsilon = 0.1": EpsilonGreedy(0.1),
    "Boltzmann, k = 0.05": Boltzmann(0.05),
}
runs = {}
for name, strategy in strategies.items():
    runs[name] = [
        train(
            room_env,
            QLearning(
                room_env.observation_space,
                room_env.action_space,
                alpha=0.1,
                gamma=1.0,
                exploration=strategy,
                seed=seed,
            ),
            episodes=episodes,
            seed=seed,
            verbose=0,
        )
        for seed in seeds
    ]
ax = plot_learning_curves(runs, window=50, title="4x3 room: return per episode while learning")
ax.axhline(optimal.V[room_env.reset(seed=0)[0]], color="0.4", ls="--", label="$V^*$(start)")
ax.legend()
plt.show()

# %% [markdown]
# **What you should see:** both curves rise from about -2 (long walks, or the -1 exit)
# to close to the optimal value 0.705 of the start cell within about 100 episodes; the
# band is the spread over seeds. $\epsilon$-greedy stays slightly below the optimum, since
# 10% of its moves are random. Boltzmann's band is wider: with $k = 0.05$ an action whose Q
# is 0.05 worse than the best is still chosen $e^{-1} \approx 37\%$ as often, and in this
# room the Q values of the start cell differ by less than that.

# %% [markdown]
# ## The learning rate $\alpha$
#
# How far is the table from $Q^*$ during training? We record, after every episode, the
# root-mean-square error of $\max_a Q(s, a)$ against value iteration's $V^*$ over the 9
# non-terminal cells (a *callback* of `train` sees the agent after each episode).

# %%
live = ~room.terminal
alphas = {
    "alpha = 0.5": 0.5,
    "alpha = 0.1": 0.1,
    "alpha = 0.01": 0.01,
    "alpha = 1 / n^0.8 per (s, a)": Polynomial(power=0.8),
}
errors = {}
for name, alpha in alphas.items():
    trace = []
    agent = QLearning(
        room_env.observation_space,
        room_env.action_space,
        alpha=alpha,
        epsilon=0.5,
        gamma=1.0,
        decay_per="visit",
        seed=0,
    )
    train(
        room_env,
        agent,
        episodes=300 if FAST else 3000,
        seed=0,
        verbose=0,
        callbacks=[
            lambda event, trace=trace: trace.append(
                np.sqrt(np.mean((event.agent.Q.max(axis=1) - optimal.V)[live] ** 2))
            )
        ],
    )
    errors[name] = trace
fig, ax = plt.subplots(figsize=(7, 3.5))
for name, trace in errors.items():
    ax.plot(np.arange(1, len(trace) + 1), trace, label=name)
ax.set(
    xlabel="episode",
    ylabel="rms over cells of max_a Q - V*",
    yscale="log",
    title="Effect of the learning rate on the 4x3 room",
)
ax.legend(loc="upper right")
plt.show()

# %% [markdown]
# **What you should see:** a large constant $\alpha$ (0.5) learns fastest at first but then
# stays noisy at a large error: each new random outcome (the 10% slips) overwrites much of
# what it knew. A small one (0.01) is steady but very slow. $\alpha = 0.1$ is a compromise;
# a rate that decays with the number of updates of each pair starts like a large $\alpha$
# and ends more precise than any constant one. This is why "you certainly should change the
# alpha value over time".

# %% [markdown]
# ## CartPole with a Q-table
#
# CartPole's state $(x, \dot x, \theta, \dot\theta)$ is continuous; a table needs discrete
# states. The GameDev Academy tutorial cuts them into **buckets** $(1, 1, 6, 12)$: the cart's
# position and velocity are ignored (1 bucket each), the pole angle gets 6 buckets and its
# angular velocity 12, for $6 \times 12 = 72$ states. The velocities are bounded by hand to
# $\pm 0.5$ m/s and $\pm 50°$/s. The tutorial *rounds* $(b - 1) \cdot \text{scaling}$, which
# makes its two end buckets half as wide as the others; `DiscretizeObservation(...,
# rule="round")` is that rule (its default, `"floor"`, cuts equal buckets like Gymnasium's).


# %%
def tutorial_cartpole(render_mode=None):
    """CartPole-v1 observed through the tutorial's (1, 1, 6, 12) buckets: Discrete(72)."""
    env = make("CartPole-v1", render_mode=render_mode)
    high = np.array(
        [env.observation_space.high[0], 0.5, env.observation_space.high[2], math.radians(50)]
    )
    return DiscretizeObservation(env, buckets=(1, 1, 6, 12), low=-high, high=high, rule="round")


cartpole = tutorial_cartpole()
print(cartpole.observation_space, cartpole.action_space)

# %% [markdown]
# The tutorial's settings: $\gamma = 1$, and learning rate and exploration rate both
# **log-decayed** per episode, $\max(0.1, \min(1, 1 - \log_{10}((t + 1)/25)))$: 1 for the first
# 25 episodes, then down to 0.1 at episode 198 and 0.1 from there on (`LogDecay`), over 1000
# episodes.

# %%
rate = LogDecay(min_value=0.1, decay=25)
t = np.arange(1000)
fig, ax = plt.subplots(figsize=(6, 2.5))
ax.plot(t, rate(t))
ax.set(
    xlabel="episode t",
    ylabel="alpha and epsilon",
    xscale="symlog",
    title="The tutorial's log decay",
)
plt.show()

# %%
cart_episodes = 150 if FAST else 1000
cart_agent = QLearning(
    cartpole.observation_space,
    cartpole.action_space,
    alpha=rate,
    epsilon=rate,
    gamma=1.0,
    decay_per="episode",
    seed=0,
)
cart_history = train(cartpole, cart_agent, episodes=cart_episodes, seed=0)
result = evaluate(tutorial_cartpole(), cart_agent, n_episodes=100, seed=10_000)
print(
    f"greedy policy over 100 new episodes: mean return {result.mean:.1f} +- {result.std:.1f} "
    f"(CartPole-v0's 'solved' is 195; v1 stops at 500)"
)
print(f"training took {cart_history.wall_time:.1f} s for {cart_history.total_steps} steps")

# %%
ax = plot_learning_curves(
    {"Q-learning, buckets (1, 1, 6, 12)": cart_history},
    window=50,
    title="CartPole-v1: return per training episode",
)
ax.axhline(195, color="0.4", ls="--", label="195")
ax.legend()
plt.show()

# %% [markdown]
# **What you should see:** returns of 10-30 (the pole falls at once) while the agent
# explores at random for the first ~25 episodes, a steep rise as $\epsilon$ and $\alpha$
# decay, then many episodes of 200 or more, up to the 500-step limit. The curve does not
# settle: with $\alpha = 0.1$ and $\epsilon = 0.1$ for ever, the table keeps changing and
# the average swings between about 150 and 450. The greedy policy, tested on 100 new
# episodes, reaches a mean above 195 in the full run. 72 states suffice because the pole's
# angle and angular velocity are what matter for balancing.

# %% [markdown]
# ## The effect of the exploration schedule
#
# The same agent with a constant $\epsilon$ instead of the log decay (the learning rate
# still decays):

# %%
schedules = {
    "log decay (tutorial)": rate,
    "constant 0.1": Constant(0.1),
    "linear 1 -> 0.1 over 500 episodes": Linear(start=1.0, end=0.1, duration=500),
}
if FAST:
    schedules.pop("linear 1 -> 0.1 over 500 episodes")
schedule_runs = {}
for name, epsilon in schedules.items():
    agent = QLearning(
        cartpole.observation_space,
        cartpole.action_space,
        alpha=rate,
        epsilon=epsilon,
        gamma=1.0,
        decay_per="episode",
        seed=0,
    )
    schedule_runs[name] = train(cartpole, agent, episodes=cart_episodes, seed=0, verbose=0)
    print(
        f"{name:35s} greedy mean return {evaluate(tutorial_cartpole(), agent, seed=10_000).mean:6.1f}"
    )
plot_learning_curves(
    schedule_runs,
    window=50,
    show_raw=False,
    title="CartPole-v1: exploration schedules (return per training episode)",
)
plt.show()

# %% [markdown]
# **What you should see:** the schedule changes both what the agent earns while learning
# and what it ends up knowing. A constant $\epsilon = 0.1$ rises earliest (it exploits from
# the start) but explores too little to learn the rarely visited states; the slow linear
# decay earns the least for 400 episodes, explores longest, and here ends with the best
# greedy policy. These are single seeds: rerun with other seeds before you trust the
# ranking; the spread between seeds is large.

# %% [markdown]
# ## Watch the learned policy
#
# One episode of the greedy policy, rendered by CartPole's `render()` (NumPy drawing, no
# pygame) and played back in the notebook (`record_episode`, `show_animation`).

# %%
episode = record_episode(
    tutorial_cartpole(render_mode="rgb_array"),
    cart_agent,
    seed=10_000,
    max_steps=50 if FAST else 500,
)
print(episode)
frame_strip(episode, n=6, title="Greedy tabular policy on CartPole-v1")
plt.show()
show_animation(episode, fps=50, max_frames=20 if FAST else 100, title="Q-learning")

# %% [markdown]
# **What you should see:** the cart shuffles left and right under the pole and keeps it
# upright, drifting slowly sideways: the table ignores the cart's position (1 bucket), so
# nothing stops the drift, and an episode ends when the cart leaves the track or at the
# 500-step limit.
#
# **Try it:** use 3 buckets for the cart's position, `(3, 1, 6, 12)`, with bounds $\pm 2.4$:
# does the drift stop?
