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
# (`DiscretizeObservation`), `tinyrl/agents/tabular_runs.py` (many learners at once, for
# the sweeps over seeds), `tinyrl/envs/vector_cartpole.py`, `tinyrl/plot/curves.py`,
# `tinyrl/plot/animation.py`.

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
    ExpectedSarsa,
    Linear,
    LogDecay,
    Polynomial,
    QLearning,
    Sarsa,
    evaluate,
    train,
)
from tinyrl.agents.tabular_runs import GridCopies, TabularRuns, run_episodes
from tinyrl.envs import DiscretizeObservation, VectorCartPole, make
from tinyrl.mdp import value_iteration
from tinyrl.plot import (
    frame_strip,
    plot_learning_curves,
    plot_q_vs_value_iteration,
    plot_values,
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
# ## On-policy or off-policy: SARSA, Q-learning and Expected SARSA on the cliff
#
# Q-learning's target takes the best next action, $\max_{a'} Q(s', a')$, whatever the agent
# will actually do: it learns the values of the *greedy* policy while it behaves
# $\epsilon$-greedily (**off-policy**). **SARSA** (from the quintuple $s, a, r, s', a'$)
# bootstraps from the action $a'$ it really takes next, random ones included, so it learns
# the values of the $\epsilon$-greedy policy it follows (**on-policy**); **Expected SARSA**
# uses the mean over that policy instead of one sample of it:
#
# $$\text{SARSA: } r + \gamma\, Q(s', a') \qquad
#   \text{Expected SARSA: } r + \gamma \sum_{a'} \pi(a' \mid s')\, Q(s', a')$$
#
# Sutton & Barto's **cliff walk** (Example 6.6) shows when the difference matters: a 4 x 12
# grid, start `S` bottom left, goal `G` bottom right, -1 per step, and the cells between them
# a cliff (`C`): stepping in costs -100 and sends the agent back to the start. Moves are
# deterministic, $\gamma = 1$, $\epsilon = 0.1$ and $\alpha = 0.5$ throughout (the book's
# setting). Code: `tinyrl/agents/tabular.py` (`Sarsa`, `ExpectedSarsa`: the three updates
# are three small functions there).

# %%
cliff_env = make("GridWorld-v0", layout="cliff")
cliff = cliff_env.unwrapped
print(cliff.render_ansi())

# %% [markdown]
# One run of each with the library's agents and the `train` loop of above, and the path
# their greedy policy takes at the end:


# %%
def greedy_path(env, agent, max_steps=60):
    """The cells the greedy policy visits from the start (at most ``max_steps`` moves)."""
    obs, _ = env.reset(seed=0)
    cells = [env.unwrapped.cell_of(obs)]
    for _ in range(max_steps):
        obs, _, terminated, _, _ = env.step(agent.act(obs, explore=False))
        cells.append(env.unwrapped.cell_of(obs))
        if terminated:
            break
    return np.array(cells)


cliff_agents = {}
for agent_class in (QLearning, Sarsa, ExpectedSarsa):
    agent = agent_class(
        cliff_env.observation_space,
        cliff_env.action_space,
        alpha=0.5,
        epsilon=0.1,
        gamma=1.0,
        seed=0,
    )
    train(cliff_env, agent, episodes=100 if FAST else 500, seed=0, verbose=0)
    cliff_agents[agent_class.__name__] = agent
fig, axes = plt.subplots(1, 3, figsize=(13, 2.6))
for ax, (name, agent) in zip(axes, cliff_agents.items()):
    path = greedy_path(cliff_env, agent)
    plot_values(cliff, agent.values(), agent.greedy_policy(), ax=ax, show_values=False)
    ax.plot(path[:, 1], path[:, 0], color="tab:blue", lw=3, alpha=0.7)
    ax.set_title(f"{name}: greedy path, {len(path) - 1} moves")
plt.tight_layout()
plt.show()

# %% [markdown]
# **What you should see:** Q-learning's greedy path runs right along the edge of the cliff
# (13 moves, the shortest path); SARSA's climbs to the top row, as far from the cliff as the
# grid allows (17 moves), and Expected SARSA's keeps one row between itself and the edge (15
# moves). Q-learning learned the best path for an agent that acts greedily; the two
# on-policy methods learned the best path for the agent they are, one that takes a random
# action 10% of the time, and next to the edge a single random "down" costs 100.

# %% [markdown]
# ### Sutton & Barto's Figure 6.4: what each earns while it learns
#
# One run is noisy: the book averages 100. Running 100 agents one after another costs
# minutes, so `tinyrl.agents.tabular_runs` runs N independent learners at once, one
# table of shape (N, 48, 4) and N copies of the grid stepped by the same NumPy operations
# (its update is held to the plain functions of `tabular.py` by a test). Each run's online
# return is averaged over 10 episodes; the line is the median over the runs of that
# average, the band holds the middle half of the runs; the printout gives plain means.

# %%
n_cliff_runs = 4 if FAST else 100
cliff_episodes = 60 if FAST else 500
methods = {"Q-learning": "q_learning", "SARSA": "sarsa", "Expected SARSA": "expected_sarsa"}
cliff_returns = {}
for name, method in methods.items():
    runs = TabularRuns(
        n_cliff_runs, cliff.n_states, 4, method=method, alpha=0.5, epsilon=0.1, gamma=1.0, seed=1
    )
    cliff_returns[name] = run_episodes(
        runs, GridCopies(cliff_env, n_cliff_runs), cliff_episodes, seed=1
    )
    settled = cliff_episodes // 5  # episodes 100 to 500: the curves have flattened
    print(
        f"{name:15s} mean return per episode from episode {settled} on: "
        f"{cliff_returns[name][:, settled:].mean():6.1f}"
    )
ax = plot_learning_curves(
    cliff_returns,
    window=10,
    band="iqr",
    title=f"Cliff walk, epsilon = 0.1, alpha = 0.5: online return ({n_cliff_runs} runs)",
)
ax.set(ylim=(-100, 0), ylabel="sum of rewards per episode (10-episode average)")
ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1))
plt.show()

# %% [markdown]
# **What you should see:** the book's Figure 6.4. After a fast rise over the first 50-100
# episodes the curves stay flat: SARSA near -25 (mean -27.4 from episode 100 on), Q-learning
# near -50 (mean -50.1), Expected SARSA best (-21.0). Q-learning's band is the widest and
# its line has dips: walking the edge while exploring, it falls off now and then, and a
# fall costs 100. The irony is the lesson: the method that learned the optimal path earns
# the least while learning, because it learned the value of a policy it does not follow.
# (With $\epsilon$ decayed to 0, Q-learning's path would be the better one.)

# %% [markdown]
# ### Figure 6.3: the learning rate, SARSA against Expected SARSA
#
# SARSA's target contains the random $a'$; Expected SARSA averages it out, so it can take
# larger steps. The book measures, for each $\alpha$, the mean return of the first 100
# episodes (*interim* performance, 50,000 runs) and over a long run (*asymptotic*, 100,000
# episodes, 10 runs); we use 50 runs of 100 episodes for interim and 10 runs of 1000
# episodes for asymptotic performance (the mean over episodes 100-999). All values of $\alpha$ run in one batch
# (`alpha=` takes an array, one learning rate per run).

# %%
sweep_alphas = np.array([0.5, 1.0]) if FAST else np.round(np.arange(0.1, 1.01, 0.1), 1)
interim_runs, interim_episodes = (2, 20) if FAST else (50, 100)
long_runs, long_episodes = (1, 30) if FAST else (10, 1000)
sweep = {}
for name, method in methods.items():
    for kind, n, episodes in (
        ("interim", interim_runs, interim_episodes),
        ("asymptotic", long_runs, long_episodes),
    ):
        runs = TabularRuns(
            n * len(sweep_alphas),
            cliff.n_states,
            4,
            method=method,
            alpha=np.repeat(sweep_alphas, n),
            epsilon=0.1,
            gamma=1.0,
            seed=2,
        )
        returns = run_episodes(runs, GridCopies(cliff_env, runs.n_runs), episodes, seed=2)
        if kind == "asymptotic":
            returns = returns[:, long_episodes // 10 :]  # without the first 100 episodes
        per_run = returns.mean(axis=1)
        sweep[name, kind] = per_run.reshape(len(sweep_alphas), n).mean(axis=1)  # (alphas,)
fig, ax = plt.subplots(figsize=(8, 4))
for (name, kind), values in sweep.items():
    colour = {"Q-learning": "tab:blue", "SARSA": "tab:orange", "Expected SARSA": "tab:green"}[name]
    ax.plot(
        sweep_alphas,
        values,
        color=colour,
        marker="o",
        ls="-" if kind == "asymptotic" else "--",
        label=f"{name}, {kind}",
    )
ax.set(
    xlabel="alpha",
    ylabel="sum of rewards per episode",
    ylim=(-160, 0),
    title="Cliff walk, epsilon = 0.1: interim (first 100 episodes) and asymptotic",
)
ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1))
ax.grid(alpha=0.3)
plt.show()
for (name, kind), values in sweep.items():
    print(f"{name:15s} {kind:10s}", " ".join(f"{v:7.1f}" for v in values))

# %% [markdown]
# **What you should see:** the book's trends. Asymptotically (solid lines) Expected SARSA is
# flat at about -21 for every $\alpha$ up to 1: its target holds no sampled $a'$, and on this
# deterministic grid a large step does no harm. SARSA matches it for small $\alpha$ (-24 to
# -25 up to 0.4) and falls apart as $\alpha \to 1$ (-38 at 0.7, -67 at 0.9, -156 at 1): every
# update is dragged by one random $a'$. Q-learning stays near -50 for every $\alpha$ (it walks
# the edge). In the first 100 episodes (dashed) larger steps help all three, since 100
# episodes is short; Expected SARSA keeps gaining up to $\alpha = 1$ (-44), SARSA flattens
# at about -70 from $\alpha = 0.5$ on and Q-learning at about -75. (In the book SARSA's
# interim curve bends down at large $\alpha$; with our 50 runs it only flattens.) Expected
# SARSA costs one sum over the actions per step and is never worse here.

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
#
# We use the tutorial's **CartPole-v0**: an episode ends after 200 steps at most, and the
# task counts as *solved* at a mean return of 195 over 100 consecutive episodes. (Gymnasium's
# CartPole-v1, which notebook 6 uses, is the same physics with a 500-step limit and a
# threshold of 475; the 195 line belongs to v0.)


# %%
def tutorial_cartpole(render_mode=None):
    """CartPole-v0 observed through the tutorial's (1, 1, 6, 12) buckets: Discrete(72)."""
    env = make("CartPole-v0", render_mode=render_mode)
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
    f"(CartPole-v0 is solved at 195 of at most 200)"
)
print(f"training took {cart_history.wall_time:.1f} s for {cart_history.total_steps} steps")

# %%
ax = plot_learning_curves(
    {"Q-learning, buckets (1, 1, 6, 12)": cart_history},
    window=50,
    title="CartPole-v0: return per training episode",
)
ax.axhline(195, color="0.4", ls="--", label="195")
ax.legend()
plt.show()

# %% [markdown]
# **What you should see:** returns around 20 (the pole falls at once) while the agent
# explores at random for the first ~25 episodes, then a steep rise as $\epsilon$ and $\alpha$
# decay, and from about episode 200 on every training episode reaches v0's 200-step limit
# (the flat line). The greedy policy, tested on 100 new episodes, scores 200.0 +- 0.0:
# solved. 72 states suffice because the pole's angle and angular velocity are what matter
# for balancing. But this is one seed; the next section asks how often that happens.

# %% [markdown]
# ## One seed proves little: the recipe over many seeds
#
# A single run can be lucky. To see how reliable a recipe is, train it on many seeds, and
# count the seeds whose greedy policy is solved (mean return >= 195 over 100 new episodes).
# Run one after another, 40 runs take 40 times as long as the run above; instead
# `TabularRuns` trains 40 independent tables at once on a `VectorCartPole` (40 CartPoles
# in one set of NumPy arrays, the same physics as `CartPole`): 10 seeds of each of four
# exploration schedules, the learning rate decayed as the tutorial does in all of them:
#
# - the tutorial's log decay (1 -> 0.1 by episode 198, then 0.1 for ever);
# - a constant $\epsilon = 0.1$;
# - a slow linear decay 1 -> 0.1 over 500 episodes;
# - the log decay with a floor of 0.01 instead of 0.1 (1 -> 0.01 by episode 245).

# %%
schedules = {
    "log decay to 0.1 (tutorial)": rate,
    "constant 0.1": Constant(0.1),
    "linear 1 -> 0.1 over 500 episodes": Linear(start=1.0, end=0.1, duration=500),
    "log decay to 0.01": LogDecay(min_value=0.01, decay=25),
}
n_seeds = 2 if FAST else 10
t = np.arange(cart_episodes + 1)
epsilon_table = np.concatenate([np.tile(eps(t), (n_seeds, 1)) for eps in schedules.values()])
sweep_runs = TabularRuns(
    len(epsilon_table), 72, 2, alpha=rate, epsilon=epsilon_table, gamma=1.0, seed=0
)  # row i: schedule i // n_seeds, its own table and its own CartPole
training = run_episodes(
    sweep_runs,
    VectorCartPole(sweep_runs.n_runs, max_episode_steps=200),
    cart_episodes,
    seed=0,
    state_of=cartpole.indices,  # observations (40, 4) -> bucket indices (40,)
)
greedy = run_episodes(
    sweep_runs,
    VectorCartPole(sweep_runs.n_runs, max_episode_steps=200),
    5 if FAST else 100,
    seed=10_000,
    explore=False,
    state_of=cartpole.indices,
)
greedy_means = greedy.mean(axis=1).reshape(len(schedules), n_seeds)  # (schedules, seeds)
for name, means in zip(schedules, greedy_means):
    print(
        f"{name:35s} solved on {np.sum(means >= 195):2d} of {n_seeds} seeds; greedy means "
        f"{np.sort(means).round().astype(int).tolist()}"
    )
ax = plot_learning_curves(
    dict(zip(schedules, training.reshape(len(schedules), n_seeds, -1))),
    window=50,
    band="iqr",
    title="CartPole-v0: exploration schedules (return per training episode)",
)
ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1))
plt.show()

# %% [markdown]
# **What you should see:** on CartPole-v0 every schedule ends solved, or nearly: the
# tutorial's log decay and the floor of 0.01 on 10 of 10 seeds, the constant 0.1 and the
# slow linear decay on 9 of 10 (their misses 194 and 191, just short of 195). What differs
# is what the agent earns while learning: the constant $\epsilon = 0.1$ exploits from the
# start and rises first, but its band keeps dipping to about 180 even after 600 episodes
# (10% random pushes still topple the pole); the slow linear decay earns least for 400
# episodes; the two log decays overlap and are at 200 by episode 220.
#
# **How reliable is the tutorial's recipe?** Ten seeds are not many. On 20 other seeds
# (100-119, used to pick the recipe) the tutorial's log decay solved 17, the log decay to
# 0.01 all 20; measured once more on 10 fresh seeds (7000-7009, with the plain `QLearning`
# and `train` of the single run above) the floor of 0.01 solved 10 of 10. On CartPole-v1,
# where episodes run to 500 steps, the tutorial's recipe is much less reliable: its greedy
# mean reached 195 on only 11 of 30 fresh seeds in the course review (issue 18), which is
# one more reason this notebook uses the tutorial's own v0. **Recipe:** the tutorial's,
# with $\epsilon$ decayed to 0.01 instead of 0.1 (`LogDecay(min_value=0.01, decay=25)`), on
# CartPole-v0.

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
    max_steps=50 if FAST else 200,
)
print(episode)
frame_strip(episode, n=6, title="Greedy tabular policy on CartPole-v0")
plt.show()
show_animation(episode, fps=50, max_frames=20 if FAST else 100, title="Q-learning")

# %% [markdown]
# **What you should see:** the cart shuffles left and right under the pole and keeps it
# upright for all 200 steps (the printout: truncated, not terminated), staying near the
# middle in this episode. The table ignores the cart's position (1 bucket), so nothing
# would stop a slow drift: in longer episodes (v1's 500 steps) that can carry the cart off
# the track.
#
# **Try it:** use 3 buckets for the cart's position, `(3, 1, 6, 12)`, with bounds $\pm 2.4$:
# does the drift stop?
