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
# # 8. DeepTraffic: a DQN drives on a seven-lane highway
#
# The first lecture ends with the course's competition (MIT 6.S094, lecture 1, 1:02:50 to
# 1:20): "a simulation, where the goal is to achieve the highest average speed you can on
# this seven lane highway full of cars". Students pick what the car sees and the network,
# train a deep Q-learning agent in the browser, and are scored by the median average speed of
# 10 runs of about 30 simulated minutes; the target is **65 mph**, the speed limit is 80 and
# the default network of the demo scores 56.56 mph.
#
# tinyrl rebuilds it with NumPy: `tinyrl/envs/highway.py` (the road and the safety system,
# read the first screen), `highway_obs.py` (the grid and the input patch),
# `highway_vector.py` (many roads at once), `highway_score.py` (the lecture's score) and the
# DQN of notebook 06 (`tinyrl/agents/dqn.py`).

# %%
import os
import time

import tinyrl

FAST = os.environ.get("TINYRL_FAST") == "1"  # set by the test suite: smaller budgets
tinyrl.use_single_threaded_blas()  # small networks: one BLAS thread is fastest

import matplotlib.pyplot as plt
import numpy as np

from tinyrl.agents import DQN, KeepBest, train
from tinyrl.agents.presets import HIGHWAY_DQN, HIGHWAY_INPUT, PRESETS
from tinyrl.envs import Highway, evaluate_highway, highway as H, make
from tinyrl.envs.highway_score import always, random_policy
from tinyrl.plot import plot_training_run, record_episode, show_animation

RUNS, MINUTES = (3, 0.5) if FAST else (10, 30)  # the lecture's protocol: 10 runs of 30 minutes
PRESET = PRESETS["Highway-v0"]  # what `tinyrl train dqn Highway-v0` runs
STEPS = 1_500 if FAST else PRESET.steps  # DQN training steps of 0.5 simulated seconds
# checkpoints every SELECT_EVERY steps, scored on VALIDATION roads (not the test roads 2000..)
SELECT_EVERY, SELECT_START = (500, 500) if FAST else (PRESET.select_every, PRESET.select_start)
VAL_RUNS, VAL_MINUTES = (2, 0.5) if FAST else (PRESET.select_runs, PRESET.select_minutes)

# %% [markdown]
# ## The grid
#
# "There are seven lanes and every single lane is broken up into blocks spatially ... the
# length of a car is about three blocks." The state is an occupancy grid, but "it's not just
# a zero one whether there's a car in there": an empty cell holds the speed limit (80 mph), a
# car's cells hold its speed, and the red car's own cells hold a large value (200 here). Row
# 0 is 50 cells ahead of the red car's front (row 50); a cell is 5 feet.

# %%
env = Highway(render_mode="rgb_array", lanes_side=2, patches_ahead=20, patches_behind=4)
obs, info = env.reset(seed=1)
for _ in range(12):
    env.step(H.SPEED_UP)
print("grid", env.grid.shape, "values:", np.unique(env.grid))
print(env.grid[38:56].astype(int))

# %% [markdown]
# The numbers above are the rows 38 to 55 around the red car (the column of 200s): 80 is
# free road, the other numbers are cars and their speeds. The same moment as a picture,
# drawn by `render()`: the red car, the other cars in blue, the learning input (cyan frame:
# 2 lanes to each side, 20 cells ahead, 4 from the front back) and the safety system's
# cells, yellow where the car may go and red where it may not.

# %%
plt.figure(figsize=(3, 6))
plt.imshow(env.render())
plt.axis("off")
plt.title("DeepTraffic, the red car")
plt.show()

# %% [markdown]
# ## The safety system
#
# "This is a system that protects you from yourself ... When it gets close to the car in
# front, it slows down for you and it doesn't let you run the car to the left of you, to the
# right of you, off the road." Two small functions of `tinyrl/envs/highway.py` are the whole
# system: `safe_lane_change` turns a lane change into occupied or off-road cells into "stay",
# and `safe_speed` caps the speed so that the car moves only into cells that are free now;
# since the car ahead only moves forward, no two cars ever overlap, whatever the network
# says. The other cars go through the same system. Random actions on 16 packed roads:

# %%
from tinyrl.envs import VectorHighway

envs = VectorHighway(16, n_cars=40)
envs.reset(seed=0)
rng = np.random.default_rng(0)
closest = np.inf
for _ in range(60 if FAST else 600):
    envs.step(rng.integers(0, 5, 16))
    r = envs.roads
    d = np.abs(r.x[:, None, :] - r.x[:, :, None])
    same = (r.lane[:, None, :] == r.lane[:, :, None]) & ~np.eye(r.x.shape[1], dtype=bool)
    both = r.active[:, None, :] & r.active[:, :, None]
    closest = min(closest, d[same & both].min())
print(f"closest front-to-front distance in one lane: {closest:.2f} cells (a car is 3)")

# %% [markdown]
# The closest two cars ever came is at least a car's length (3 cells): never a collision.
# `tests/envs/test_highway.py` also checks the other side: with `safe_speed` switched off,
# the same random driving overlaps cars within 100 steps.
#
# ## What the network sees: the input patch and the temporal window
#
# "You can choose how far ahead it sees, behind, how far to the left and right." **lanes
# side** is the number of lanes to each side, **patches ahead** the cells ahead of the front,
# **patches behind** the cells from the front back (so they start with the car itself), and
# the **temporal window** stacks the last inputs and actions. The lecture's example has 135
# inputs: 1 lane to each side, 10 ahead, 0 behind is 30 cells, and a window of 3 gives
# $(3 + 1) \cdot 30 + 3 \cdot 5 = 135$.

# %%
for options in [
    dict(lanes_side=1, patches_ahead=10, patches_behind=0, temporal_window=3),
    dict(lanes_side=0, patches_ahead=1, patches_behind=0, temporal_window=0),
    HIGHWAY_INPUT,
]:
    print(options, "->", Highway(**options).observation_space.shape)

# %% [markdown]
# tinyrl's DQN below uses `HIGHWAY_INPUT` (`tinyrl/agents/presets.py`): one lane to each
# side, 30 cells ahead, 3 from the front back, a window of 1 and the values divided by 80
# (`normalize=True`, so that the inputs are near 1 rather than near 80), 203 numbers.
#
# ## Baselines
#
# The score: the median over 10 runs of the average speed in 30 simulated minutes
# (`evaluate_highway`, all 10 roads stepped together, so it takes seconds). Three policies
# that need no learning: always stay, always speed up, and random.

# %%
baselines = {
    "always stay": always(H.STAY),
    "always speed up": always(H.SPEED_UP),
    "random": random_policy(0),
}
scores = {}
for name, policy in baselines.items():
    start = time.perf_counter()
    scores[name] = evaluate_highway(policy, runs=RUNS, minutes=MINUTES, seed=2000)
    print(f"{name:16s} {scores[name].median:5.1f} mph  ({time.perf_counter() - start:.1f} s)")

# %% [markdown]
# In the full run (and on every other set of 10 roads we tried): always stay scores 21 to 24
# mph (the safety system brakes behind the first slow car and "stay" never speeds up
# again), random 14 to 15 mph (a fifth of its steps are "slow down"), and always speed up
# 56.5 mph, almost exactly the lecture's default network (56.56): it drives at the speed of
# the slowest car ahead in its lane, and the safety system keeps it there, far below the
# limit.
#
# ## The network and its training
#
# The brain is tinyrl's DQN (notebook 06): a 203-64-64-5 ReLU network, Adam at 5e-4,
# $\gamma = 0.95$, double DQN, a replay memory of 100,000 steps, epsilon from 1 to 0.02 over
# 20,000 steps. The reward is the speed over the limit, v / 80, every half second, so the
# mean reward times 80 is the average speed. An episode is 2 simulated minutes (240 steps).

# %%
env = make("Highway-v0", **HIGHWAY_INPUT)
agent = DQN(env.observation_space, env.action_space, seed=0, **HIGHWAY_DQN)
print(agent.q_network)


def validation_score(agent):
    """The protocol's median on roads 3000.. (neither training roads nor the test roads)."""
    return evaluate_highway(agent, VAL_RUNS, VAL_MINUTES, seed=3000, **HIGHWAY_INPUT).median


keep = KeepBest(validation_score, every=SELECT_EVERY, start=SELECT_START)
start = time.process_time()
history = train(env, agent, total_steps=STEPS, seed=0, verbose=0 if FAST else 1, callbacks=keep)
train_cpu = time.process_time() - start
last_score = validation_score(agent)
keep.restore(agent)  # the best checkpoint's weights
print(f"{history.total_steps:,} steps, {agent.updates:,} gradient steps, {train_cpu:.0f} s of CPU")
print(f"kept the checkpoint at {keep.best_steps:,} steps (validation: {keep.best_score:.2f} mph)")
print(f"(the last network, at {history.total_steps:,} steps, scored {last_score:.2f} mph there)")

# %%
ax = plot_training_run(history, title="DQN on Highway-v0 (return = 3 x average speed in mph)")
plt.show()
steps_at, val_scores = zip(*keep.scores)
plt.figure(figsize=(6, 2.6))
plt.plot(np.array(steps_at) / 1000, val_scores, "o-", label="checkpoint's validation score")
plt.plot(keep.best_steps / 1000, keep.best_score, "r*", ms=14, label="kept")
plt.axhline(65, color="tab:green", ls="--", label="65 mph target")
plt.xlabel("training steps (thousands)")
plt.ylabel("mph")
plt.legend(loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize=8)
plt.show()

# %% [markdown]
# The training return of an episode is 240 steps of v / 80, so 3 times the average speed in
# mph (a return of 210 is 70 mph). In the full run (seed 0, 200,000 steps, 432 s of CPU) it
# falls from about 150 to 95 while epsilon is high, climbs to about 180 (60 mph) by episode
# 100 (24,000 steps), past always speed up's 170, to about 200 by episode 200, and stays near
# 205 (68 mph) for the rest; exploration (2 % random actions) keeps the training curve below
# what the greedy policy does.
#
# The second figure is why the run keeps a checkpoint rather than the last network. Every
# 10,000 steps from 30,000 on, `KeepBest` scored the greedy car by the protocol on 5
# validation roads of 10 minutes (roads 3000..3004, used neither for training nor for the
# score below). The scores swing by up to 18 mph between neighbouring checkpoints (70 at
# 60,000 steps, 54 at 130,000, 71 at 160,000, 59 at 180,000) although the training curve is
# flat: DQN's greedy policy does not improve monotonically. The kept one is the 190,000-step
# network (71.9 mph there; the last network, at 200,000 steps and never a checkpoint, scored
# 72.1).
#
# ## The score, by the lecture's protocol

# %%
scores["DQN"] = evaluate_highway(agent, runs=RUNS, minutes=MINUTES, seed=2000, **HIGHWAY_INPUT)
names = list(scores)
plt.figure(figsize=(6, 3))
for i, name in enumerate(names):
    plt.scatter(scores[name].speeds, np.full(RUNS, i), alpha=0.6)
    plt.plot([scores[name].median] * 2, [i - 0.3, i + 0.3], "k")
plt.axvline(65, color="tab:green", ls="--", label="the students' target, 65 mph")
plt.axvline(80, color="tab:red", ls=":", label="speed limit")
plt.yticks(range(len(names)), names)
plt.xlabel("average speed of a run (mph); bar: the median, the score")
plt.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
plt.show()
print({name: round(s.median, 2) for name, s in scores.items()})

# %% [markdown]
# Each dot is one run, each bar the score. The trained car of the full run (seed 0) scored
# 70.1 mph, its ten runs between about 69 and 72: above the students' 65 mph target, the
# demo's 56.56 and every baseline (always speed up 56.7, always stay 17.6, random 15.4). It is
# not a lucky seed: `tinyrl train dqn Highway-v0 --seed S`, the same training and
# checkpoint rule, scored 72.0, 71.8 and 70.2 mph on seeds 21, 22 and 23 (7.6 minutes of
# CPU each), seeds that played no part in choosing the settings. Without the checkpoint
# rule the same network settings had scored 63.5, 69.4 and 70.2 on three other seeds after
# 150,000 steps: the kept checkpoint is what makes "above 70" hold on every seed tried, by
# a small margin.
#
# ## Where it still slows down
#
# A two-minute drive of the trained car, with the moments the safety system had to act:

# %%
env = make("Highway-v0", render_mode="rgb_array", **HIGHWAY_INPUT)
episode = record_episode(env, agent, seed=3000, max_steps=60 if FAST else 240)
speeds, braked, refused = [], 0, 0
obs, _ = env.reset(seed=3000)
for _ in range(len(episode)):
    action = agent.act(obs, explore=False)
    obs, _, _, _, info = env.step(action)
    speeds.append(info["speed"])
    refused += info["action"] != action
speeds = np.array(speeds)
plt.figure(figsize=(7, 2.5))
plt.plot(np.arange(len(speeds)) * H.DT, speeds)
plt.axhline(80, color="tab:red", ls=":")
plt.xlabel("simulated seconds")
plt.ylabel("speed (mph)")
plt.title("the trained car's speed in one episode")
plt.show()
print(f"below 79 mph on {np.mean(speeds < 79):.0%} of the steps; lane changes refused: {refused}")
slow = np.sort(np.argsort(speeds)[:4])  # the steps of its four lowest speeds
fig, axes = plt.subplots(1, 4, figsize=(7, 4), layout="constrained")
for ax, t in zip(axes, slow):
    ax.imshow(episode.frames[t + 1])  # the frame after step t
    ax.set_title(f"t = {t * H.DT:.1f} s\n{speeds[t]:.0f} mph", fontsize=9)
    ax.axis("off")
fig.suptitle("its four slowest moments")
plt.show()

# %% [markdown]
# What to look for (from the full run, seed 0): the car drives at the limit almost all the
# time (below 79 mph on 12 % of the steps of this drive, most of them its first 5 s from the
# 62 mph start) and changes lanes when a slower car comes close. It still loses speed in one
# way. At about 105 s it reaches a slow car in the leftmost lane while the lane to its right
# is taken: the safety system brakes it to that car's 52 mph and refuses the lane change
# (the red cells in the frames; 2 refusals in this drive), and the car waits until the gap
# opens (yellow). Every such stop costs twice: at 2 mph per half second, getting back from
# 52 to 80 mph takes 7 seconds. A better driver would leave the lane earlier, while the gap
# beside it is still open, which needs more cells ahead or a longer window.

# %%
show_animation(episode, fps=8, max_frames=60 if FAST else 240)

# %% [markdown]
# ## Try it
#
# - Give it more input (`lanes_side=2`, `patches_behind=10`) or a longer window: does it
#   pass more cars, or just learn more slowly?
# - The lecture's own network has one hidden layer of 10 units on the 135 inputs: train
#   `DQN(..., hidden=(10,))` on `make("Highway-v0", normalize=True)` and score it.
# - From the command line: `tinyrl train dqn Highway-v0` trains this setting with a progress
#   bar and writes `model.npz` and `learning_curve.png`, and prints the protocol's score.
