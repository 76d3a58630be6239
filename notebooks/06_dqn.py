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
# # 6. Deep Q-networks
#
# A Q-table has one entry per state and action. That works for 72 CartPole buckets, not for
# the world as pixels. **Deep Q-learning** replaces the table by a neural network
# $Q_\theta(s, a)$ and trains it on the TD error, with the tricks that make it work: experience
# replay, a fixed target network and reward clipping (MIT 6.S094, lecture 1, 38:03-57:00;
# "Reinforcement learning from zero to deep", Deep Q-learning).
#
# Code: `tinyrl/agents/dqn.py` (the whole algorithm, read it top to bottom),
# `tinyrl/agents/replay.py` (the replay memory), `tinyrl/nn/network.py` (the Q-network),
# `tinyrl/agents/training.py` (the loop).

# %%
import os
import time

import tinyrl

FAST = os.environ.get("TINYRL_FAST") == "1"  # set by the test suite: smaller budgets
# A 4-128-128-2 network is too small for multi-threaded BLAS: its threads only wait for each
# other (8x slower on a busy 2-core machine). Must come before NumPy is first imported.
tinyrl.use_single_threaded_blas()

import matplotlib.pyplot as plt
import numpy as np

from tinyrl.agents import DQN, Batch, LogDecay, QLearning, ReplayBuffer, evaluate, train
from tinyrl.envs import DiscretizeObservation, FrameStack, TransformObservation, make
from tinyrl.envs.spaces import Box
from tinyrl.plot import (
    frame_strip,
    moving_average,
    plot_learning_curves,
    record_episode,
    show_animation,
)

# %% [markdown]
# ## Representation matters: why a table fails
#
# "If you just take in a pixel, this game is a collection of 84 by 84 pixels ... you look
# at four images ... grayscale with 256 gray levels." One state is then one of
# $256^{84 \cdot 84 \cdot 4}$ screens:

# %%
digits = 84 * 84 * 4 * np.log10(256)
print(
    f"256^(84*84*4) = 10^{digits:,.0f} states: a number with {int(digits) + 1:,} digits "
    f"(about 10^80 atoms in the universe)"
)

# %% [markdown]
# A table must visit every one of its states, and learns nothing about a state from its
# neighbours. Even on CartPole a finer table needs more experience: more states, each
# visited less often. To compare table sizes fairly the schedule must not favour one of
# them: notebook 5's log decay counts *episodes* and was tuned for 72 states (it ends
# exploring at episode 198, long before a 41,472-state table has seen its states). Here
# each state gets its own clock instead (`decay_per="visit"`): $\epsilon$ decays with the
# visits of $s$, $\alpha$ with the updates of $(s, a)$, by the same log decay
# ($\max(0.05, \min(1, 1 - \log_{10}((n + 1) / 10)))$: 1 for the first 10 visits, 0.05
# after 178), whatever the table's size. Same agent as notebook 5 otherwise, bounds
# $\pm 2.4$ m, $\pm 0.5$ m/s, $\pm 0.21$ rad, $\pm 0.87$ rad/s, 5 seeds per table.

# %%
bounds = np.array([2.4, 0.5, 0.21, 0.87])
table_episodes = 30 if FAST else 600
table_seeds = (0,) if FAST else (0, 1, 2, 3, 4)
tables = {}
for buckets in ((1, 1, 6, 12), (3, 3, 12, 24), (6, 6, 24, 48)):
    env = DiscretizeObservation(make("CartPole-v1"), buckets=buckets, low=-bounds, high=bounds)
    rate = LogDecay(min_value=0.05, decay=10)
    histories, visited = [], []
    for seed in table_seeds:
        agent = QLearning(
            env.observation_space,
            env.action_space,
            alpha=rate,
            epsilon=rate,
            gamma=1.0,
            decay_per="visit",
            seed=seed,
        )
        histories.append(train(env, agent, episodes=table_episodes, seed=seed, verbose=0))
        visited.append(np.mean(agent.visits.sum(axis=1) > 0))
    tables[buckets] = histories
    last = [history.returns[-100:].mean() for history in histories]
    print(
        f"buckets {buckets}: {env.observation_space.n:6d} states, "
        f"{np.mean(visited):5.1%} of them ever visited, mean return of the last 100 "
        f"episodes per seed {np.round(last).astype(int).tolist()}"
    )

ax = plot_learning_curves(
    {f"{np.prod(buckets):,} states {buckets}": runs for buckets, runs in tables.items()},
    window=25,
    band="iqr",
    title="Tabular Q-learning on CartPole-v1, rates decayed per visit",
)
ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1))
plt.show()

# %% [markdown]
# **What you should see** (median of 5 seeds, the band holds the middle three): the 72-state
# table climbs first, to about 150 by episode 100, stays between 110 and 150 until about
# episode 400 and then jumps to about 480; the means of its last 100 episodes per seed are
# 500, 489, 478, 413 and 471, and a 25-episode mean first reached 475 at episodes 143, 419,
# 432, 532 and 569. The 2,592-state table starts climbing only around episode 200, but
# steadily (between episodes 280 and 400 its median is mostly above the 72-state plateau)
# and ends at 266-448 (median 355), still climbing: one of its 5 seeds reached a 25-episode
# mean of 475. The 41,472-state table stays at a random policy's returns (20-25 in every 100
# episodes of every seed), and the printout shows that it has visited only 5.7% of its
# states (2,592: 34.8%, 72: 97.8%): every state must be learned on its own, so the finer the
# table, the more experience it needs. A network does better because nearby states get
# nearby Q values for free: it *generalises*. (With notebook 5's per-episode decay for every
# size instead, the earlier version of this cell, the finer tables stayed near a random
# policy's returns, 45 and 16: that showed that a schedule tuned for 72 states stops
# exploring too early for 41,472, not how fast each table learns.)

# %% [markdown]
# ## The Q-network
#
# A network maps the 4 numbers of a CartPole state to one Q value per action, so one
# forward pass scores every action: $s \mapsto (Q_\theta(s, \text{left}), Q_\theta(s, \text{right}))$.
# tinyrl's DQN uses an MLP with ReLU hidden layers and a linear output (Q values are not
# bounded), the `tinyrl.nn.MLP` of notebooks 2 and 3.

# %%
env = make("CartPole-v1")
agent = DQN(env.observation_space, env.action_space, seed=0)
print(agent.q_network)
obs, info = env.reset(seed=0)
print("state", obs.round(3), "-> Q values", agent.q_values(obs).round(4), "(random weights)")
print(agent.config)

# %% [markdown]
# ## The loss: TD error with the target held fixed
#
# For a transition $(s, a, r, s')$ the network's guess $Q_\theta(s, a)$ is pulled towards
# the **TD target**
#
# $$y = r + \gamma \max_{a'} Q_{\theta^-}(s', a') \qquad (y = r \text{ if } s' \text{ is terminal})$$
#
# with the loss $L(\theta) = \mathbb{E}\left[\tfrac12 (y - Q_\theta(s, a))^2\right]$, tinyrl's default
# (`loss="huber"` is the alternative many DQNs use: the same near 0, its gradient clipped to
# $[-1, 1]$ for large errors).
# $y$ plays the part of a label in supervised learning: it is computed with the weights
# $\theta^-$ of the **target network** and is *not differentiated*, so the gradient is
# $-(y - Q_\theta(s, a)) \nabla_\theta Q_\theta(s, a)$ and reaches only the output of the action
# taken. *Terminated* (the pole fell) means no bootstrap; *truncated* (the 500-step limit)
# still bootstraps, since the state has a future.
#
# tinyrl's `DQN` uses **double DQN** by default (van Hasselt et al., 2016): the online
# network picks the next action and the target network scores it,
# $y = r + \gamma\, Q_{\theta^-}\big(s', \arg\max_{a'} Q_\theta(s', a')\big)$, which curbs
# the max's habit of overestimating. `double=False` gives the lecture's formula above.

# %%
buffer = ReplayBuffer(100, env.observation_space.shape, seed=0)
env.action_space.seed(0)
obs, _ = env.reset(seed=0)
for t in range(40):  # 40 random transitions
    action = env.action_space.sample()
    next_obs, reward, terminated, truncated, _ = env.step(action)
    buffer.add(obs, action, reward, next_obs, terminated, truncated)
    obs = next_obs if not (terminated or truncated) else env.reset()[0]
rows = np.r_[2:5, np.flatnonzero(buffer.terminated)]  # 3 transitions, then every fall of the pole
batch = Batch(
    buffer.obs[rows],
    buffer.actions[rows],
    buffer.rewards[rows],
    buffer.next_obs[rows],
    buffer.terminated[rows],
    buffer.truncated[rows],
)
y = agent.td_targets(batch.rewards, batch.next_obs, batch.terminated)
loss, grad_q, info = agent.loss_gradient(batch)
print("actions taken     ", batch.actions)
print("terminated        ", batch.terminated)
print("TD targets y      ", y.round(3), " (= r = 1 where terminated: no bootstrap)")
print("dL/dQ(s, .) per transition (only the taken action's column is non-zero):\n", grad_q.round(4))

# %% [markdown]
# ## Experience replay
#
# Consecutive states of one episode are almost the same state: training on them in order
# is like studying one page of a book a hundred times. The **replay memory** keeps the last
# `buffer_size` transitions and each gradient step trains on a random mini-batch of them,
# so a batch mixes many moments and old experiences are used again ("the good old times").

# %%
buffer = ReplayBuffer(5_000, env.observation_space.shape, seed=0)
obs, _ = env.reset(seed=0)
for t in range(5_000):
    action = env.action_space.sample()
    next_obs, reward, terminated, truncated, _ = env.step(action)
    buffer.add(obs, action, reward, next_obs, terminated, truncated)
    obs = next_obs if not (terminated or truncated) else env.reset()[0]
print(buffer)
in_order = buffer.obs[:64, 2]  # pole angles of 64 consecutive steps
sampled = buffer.sample(64).obs[:, 2]  # pole angles of a replayed mini-batch
print(
    f"correlation of the pole angle with the next one: in order "
    f"{np.corrcoef(in_order[:-1], in_order[1:])[0, 1]:.2f}, replayed batch "
    f"{np.corrcoef(sampled[:-1], sampled[1:])[0, 1]:.2f}"
)

# %% [markdown]
# ## Four frames, not one
#
# "You look at four images": one screen shows where the ball is, not where it is going.
# DQN on Atari stacks the last 4 frames into one observation (`tinyrl.envs.FrameStack`),
# so that the network can read velocities off the differences. CartPole's state already
# holds its velocities; keep only the positions $(x, \theta)$ and the pole's motion is
# gone, until two stacked observations bring it back:

# %%
cart = make("CartPole-v1")
low, high = cart.observation_space.low[[0, 2]], cart.observation_space.high[[0, 2]]
positions_only = TransformObservation(cart, lambda obs: obs[[0, 2]], Box(low, high))  # (x, theta)
stacked = FrameStack(positions_only, 2)
obs, _ = stacked.reset(seed=0)
print("stacked observation, oldest first:", obs.round(4).tolist())
for t in range(3):
    theta_dot_before = stacked.unwrapped.state[3]  # hidden from the agent
    obs, *_ = stacked.step(1)
    (x0, theta0), (x1, theta1) = obs
    print(
        f"step {t + 1}: shape {obs.shape}, (theta - previous theta) / 0.02 s = "
        f"{(theta1 - theta0) / 0.02:+.3f} rad/s; the hidden theta_dot before the step: "
        f"{theta_dot_before:+.3f}"
    )

# %% [markdown]
# **What you should see:** after `reset` both frames are the same observation (the stack is
# padded with copies of the first); from then on the difference of the two frames divided
# by the time step $\tau = 0.02$ s is exactly the hidden $\dot\theta$ of the step between
# them (Euler's method moves $\theta$ by $\tau \dot\theta$ with the velocity before the
# step), information a network fed with stacked frames can use. Atari's stack of 4 also shows
# acceleration and survives a frame in which an object flickers out.

# %% [markdown]
# ## The target network and reward clipping
#
# If $y$ were computed with the network being trained, every step would move the label it
# is trained towards ("a state of change in the morning"). DQN keeps a copy $\theta^-$
# fixed and sets $\theta^- \leftarrow \theta$ every `target_update_interval` steps
# (`DQN.sync_target`). **Reward clipping** (`reward_clip=1`) clips every reward to [-1, 1]
# (on Atari, whose scores are whole numbers, that leaves -1, 0 or +1) so that one learning
# rate fits every game; CartPole's rewards are already +1, so it
# changes nothing here.

# %% [markdown]
# ## Solving CartPole
#
# The whole algorithm, run by the same `train` loop as the tabular agents, with a greedy
# evaluation of 10 episodes every 2,500 steps. CartPole-v1 counts as solved at an average
# return of 475 (of at most 500). Five seeds, `DQN`'s default hyper-parameters.

# %%
dqn_steps = 1_500 if FAST else 50_000
seeds = (0,) if FAST else (0, 1, 2, 3, 4)
eval_every = 500 if FAST else 2_500


def run(seed, agent_class=DQN, **hyperparameters):
    """Train a DQN on CartPole-v1 with periodic greedy evaluations; returns (agent, history)."""
    env, eval_env = make("CartPole-v1"), make("CartPole-v1")
    agent = agent_class(env.observation_space, env.action_space, seed=seed, **hyperparameters)
    history = train(
        env,
        agent,
        total_steps=dqn_steps,
        seed=seed,
        eval_env=eval_env,
        eval_every=eval_every,
        eval_episodes=10,
        verbose=1,
    )
    return agent, history


start = time.perf_counter()
dqn_runs = [run(seed) for seed in seeds]
minutes = (time.perf_counter() - start) / 60
for seed, (agent, history) in zip(seeds, dqn_runs):
    final = evaluate(make("CartPole-v1"), agent, n_episodes=100, seed=1_000 + seed)
    print(
        f"seed {seed}: best evaluation {history.eval_returns.max():.0f}, "
        f"final greedy mean over 100 episodes {final.mean:.1f}"
    )
print(f"{len(seeds)} runs of {dqn_steps:,} steps in {minutes:.1f} min")


# %%
def plot_evaluations(runs_by_name, ax, title):
    """Median greedy evaluation return over seeds against training steps, with the band from
    the 25th to the 75th percentile (the middle half of the seeds); the legend outside."""
    for name, runs in runs_by_name.items():
        steps = runs[0][1].eval_steps  # (evaluations,)
        returns = np.stack([history.eval_returns for _, history in runs])  # (seeds, evaluations)
        seeds_text = f"{len(runs)} seed{'s' if len(runs) > 1 else ''}"
        (line,) = ax.plot(
            steps, np.median(returns, axis=0), marker="o", ms=3, label=f"{name} ({seeds_text})"
        )
        low, high = np.percentile(returns, [25, 75], axis=0)
        ax.fill_between(steps, low, high, color=line.get_color(), alpha=0.2)
    ax.axhline(475, color="0.4", ls="--", label="solved (475)")
    ax.set(
        xlabel="environment steps",
        ylabel="greedy return (10 episodes)",
        title=title,
        ylim=(0, 520),
    )
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1))


def fraction_solved(runs, last=3):
    """Fraction of the seeds whose last ``last`` evaluations all reached 475."""
    return np.mean([np.all(history.eval_returns[-last:] >= 475) for _, history in runs])


fig, axes = plt.subplots(1, 2, figsize=(14, 3.8), gridspec_kw={"wspace": 0.7})
plot_evaluations({"DQN": dqn_runs}, axes[0], "DQN on CartPole-v1: greedy evaluations")
for seed, (agent, history) in zip(seeds, dqn_runs):
    axes[1].plot(
        np.cumsum(history.lengths), moving_average(history.returns, 10), label=f"seed {seed}"
    )
axes[1].set(
    xlabel="environment steps",
    ylabel="return (moving average of 10)",
    title="Training episodes (epsilon-greedy)",
    ylim=(0, 520),
)
axes[1].legend(loc="upper left", bbox_to_anchor=(1.01, 1))
plt.show()

# %% [markdown]
# **What you should see:** on the left, the median greedy return over the 5 seeds (the
# band holds the middle three) wanders between about 120 and 250 for the first 30,000
# steps, then climbs to the 500-step limit (above the dashed 475): the first evaluation of
# 475 or more came at 32,500 steps for seeds 0 and 3, 37,500 for seed 2, 42,500 for seed 1
# and 45,000 for seed 4, and the median held 500 from 37,500 to 47,500 steps. Learning is
# not monotone: seed 0 scored 500 at 32,500 steps, fell to 128, held 500 from 37,500 to
# 47,500 and fell to 118 in the last evaluation; seed 4 scored 500 once, at 45,000, and
# ended at 127. Only 2 of the 5 seeds (1 and 2) kept all of their last three evaluations
# above 475, and the final greedy means over 100 episodes (the printout) were 119, 500,
# 500, 458 and 130: one of DQN's known instabilities. That is why `tinyrl train dqn` stops
# as soon as an evaluation solves the task and keeps that network. On the right, the
# training episodes (they still take random actions with $\epsilon = 0.04$) climb to about
# 200-250 by 10,000 steps, sink back to about 150 and rise again only after 35,000 steps,
# with the same swings.

# %% [markdown]
# ## Ablation: without replay, without a target network
#
# Each trick is removed with everything else held fixed, 5 seeds each:
#
# - **no target network**: $\theta^- \leftarrow \theta$ after *every* gradient step, so the
#   label $y$ moves with each step. (`target_update_interval` counts environment steps, and
#   the default trains in bursts of `gradient_steps` between them, so this takes a two-line
#   subclass that syncs inside `update`.)
# - **replay against no replay, the same updates**: both variants take 2 gradient steps of
#   a 64-transition batch every 4 environment steps (`train_freq=4, gradient_steps=2`: the
#   default's 0.5 gradient steps per environment step, spread evenly, 24,500 in all), so
#   both make the same number of updates and, on average, use each transition 32 times.
#   They differ only in the memory the batch is drawn from: the last 100,000 transitions
#   (replay: old and new moments mixed), or only the last 64 (`buffer_size=64`: no replay,
#   each batch is the last second of play). Shrinking the buffer of the default DQN
#   (`train_freq=256, gradient_steps=128`) instead would also throw away 192 of every 256
#   transitions and fit the same 64 for 128 steps: a strawman, not the effect of replay.


# %%
class NoTargetDQN(DQN):
    """DQN whose target network is the online network at every gradient step."""

    def update(self):
        self.sync_target()  # theta^- <- theta, then the step
        return super().update()


evenly = dict(train_freq=4, gradient_steps=2)  # 2 gradient steps every 4 environment steps
ablation_runs = {
    "no target network": [run(seed, agent_class=NoTargetDQN) for seed in seeds],
    "replay (last 100,000), 2 per 4 steps": [run(seed, **evenly) for seed in seeds],
    "no replay (last 64), 2 per 4 steps": [run(seed, buffer_size=64, **evenly) for seed in seeds],
}

for name, runs in {"DQN": dqn_runs, **ablation_runs}.items():
    best = [int(history.eval_returns.max()) for _, history in runs]
    last = [int(history.eval_returns[-1]) for _, history in runs]
    print(
        f"{name:>37}: best evaluation per seed {best}, last {last}, "
        f"last 3 evaluations all >= 475 on {fraction_solved(runs):.0%} of the seeds"
    )

fig, axes = plt.subplots(2, 1, figsize=(10, 7), sharex=True)
plot_evaluations(
    {"DQN": dqn_runs, "no target network": ablation_runs["no target network"]},
    axes[0],
    "Ablation on CartPole-v1: the target network",
)
axes[0].set(xlabel="")  # the axes share the bottom one's step axis
plot_evaluations(
    {name: runs for name, runs in ablation_runs.items() if "replay" in name},
    axes[1],
    "Ablation on CartPole-v1: replay, with the same gradient steps",
)
plt.tight_layout()
plt.show()

# %% [markdown]
# **What you should see:** one good evaluation proves little; look at whether the median
# *stays* above 475, and at the printed fraction of seeds whose last three evaluations all
# solved the task. Top: without a target network the Q values chase their own moving
# targets. 4 of the 5 seeds touched 500 (the fifth peaked at 387) but none held it: their
# last evaluations were 37, 100, 133, 127 and 151, the median stays between about 120 and
# 175 after 27,500 steps, and no seed ends solved, against 2 of 5 (40%) with the target
# network. Bottom: this run contradicts the textbook's expectation. With the same gradient
# steps and the same average reuse of every transition, the variant *without* replay did
# better: its median climbed slowly but steadily and was 500 in the last three evaluations,
# every seed reached 499 or 500, the last evaluations were 500, 332, 500, 317 and 500, and 2
# of 5 seeds ended solved. With replay, 4 of 5 seeds reached 475 early (at 12,500 to 25,000
# steps), then collapsed (seed 0 recovered to 500 in its last two evaluations): the median
# stays at or below 200 after 27,500 steps, the last evaluations were 500, 14, 9, 30 and
# 115, and no seed ends solved. One thing both variants share may matter: with 2 gradient
# steps every 4 environment steps, the target network, copied every 10 environment steps, is
# at most 5 gradient steps old (the default holds it through a burst of 128), so both learn
# with an almost moving target, the top panel's failure mode. With the target held for 128
# gradient steps instead (add `target_update_interval=256` to `evenly`: the same 5 seeds,
# measured by the author outside this run), the order flipped: replay ended solved on 2 of 5
# seeds (seeds 3 and 4 held 500 from 37,500 and 35,000 steps on) and no replay on none (its
# last evaluations 500, 204, 143, 179 and 436). In these runs replay helped only together
# with a target that stays put; five seeds of two settings show what happens on CartPole,
# not a law.

# %% [markdown]
# ## Watch the learned policy

# %%
best_agent = max(dqn_runs, key=lambda run: run[1].eval_returns[-1])[0]
episode = record_episode(
    make("CartPole-v1", render_mode="rgb_array"),
    best_agent,
    seed=2_024,
    max_steps=50 if FAST else 500,
)
print(episode)
frame_strip(episode, n=6, title="DQN's greedy policy on CartPole-v1")
plt.show()
show_animation(episode, fps=50, max_frames=20 if FAST else 100, title="DQN")

# %% [markdown]
# **What you should see:** unlike the table of notebook 5, which ignored the cart's
# position, the network sees all four numbers: the pole stays upright and the cart stays
# near the middle for the whole 500 steps (truncated, not terminated).
#
# **Try it:** `DQN(..., hidden=(16,))`, `double=False`, `loss="huber"` or a larger `lr`: which of
# them still solves CartPole, and how fast? Initial weights matter too: with the zoo's
# settings (`hidden=(256, 256), lr=2.3e-3, loss="huber", double=False`), PyTorch's start
# `init="pytorch"` instead of Glorot's kept the policy above 475 to the end on 13 of 20 seeds
# instead of 2 (`benchmarks/bench_dqn.py`).
