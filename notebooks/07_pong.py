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
# # 7. Policy gradients from pixels: Pong
#
# DQN learns the value of each move. The second lecture (Gorner, "Tensorflow and deep
# reinforcement learning, without a PhD", the Pong talk) learns the moves themselves: a
# network looks at the pixels, gives three probabilities (up, stay, down), a move is sampled
# from them, and after each point every move of the rally is made more likely if the point
# was won and less likely if it was lost. That is **REINFORCE**, the simplest policy
# gradient, and the talk shows it beating Pong's computer opponent.
#
# Code: `tinyrl/envs/pong_core.py` (the game), `tinyrl/envs/pong.py` and
# `tinyrl/envs/vector_pong.py` (one game, many games at once), `tinyrl/agents/reinforce.py`
# (the whole algorithm, its math on the first screen), `tinyrl/agents/run_reinforce.py` (the
# `tinyrl train reinforce Pong-v0` job).

# %%
import json
import os
import time
from importlib import resources

import tinyrl

FAST = os.environ.get("TINYRL_FAST") == "1"  # set by the test suite: smaller budgets
tinyrl.use_single_threaded_blas()  # before NumPy loads: one BLAS thread is faster here

import matplotlib.pyplot as plt
import numpy as np

from tinyrl.agents import REINFORCE
from tinyrl.agents.reinforce import (
    discounted_returns,
    normalise_returns,
    policy_gradient_loss,
    sample_actions,
    softmax,
)
from tinyrl.agents.run_reinforce import DEFAULT_STEPS, train_reinforce
from tinyrl.envs import FrameDifference, Pong
from tinyrl.plot import (
    plot_points_per_game,
    plot_rally,
    pong_weight_images,
    record_episode,
    show_animation,
)

# %% [markdown]
# ## Frames and their difference
#
# `Pong-v0` draws the game in NumPy: the agent's paddle on the right (green, as in Atari
# Pong), an opponent on the left that *tracks the ball* with a limited paddle speed, and the
# ball, whose outgoing angle depends on where it hits the paddle. A point is +1 or -1 and a
# game ends at 21 points. An observation is a grey frame, 80x80 by default (the size everyone
# preprocesses Atari Pong to); `frame_shape=(40, 40)` draws the same game coarser.
#
# "If the ball is static here you can't see if the ball is moving forward or backward ... so
# you feed the difference between two consecutive frames" (the talk).

# %%
env = Pong(frame_shape=(80, 80), render_mode="rgb_array")
frame0, _ = env.reset(seed=3)
for _ in range(6):
    frame1, *_ = env.step(0)  # up
fig, axes = plt.subplots(1, 4, figsize=(11, 3))
small, _ = Pong(frame_shape=(40, 40)).reset(seed=3)
for ax, image, title in zip(
    axes,
    (env.render(), frame1, frame1 - frame0, small),
    ("the game", "a frame (80x80)", "frame difference", "the same start, 40x40"),
):
    ax.imshow(image, cmap="RdBu_r" if "difference" in title else "gray", vmin=-1, vmax=1)
    ax.set_title(title, fontsize=9)
    ax.axis("off")
plt.show()

# %% [markdown]
# **What you should see:** the frame shows where things are, the difference (red new, blue
# old) where they move: the ball's two pixels, the agent's paddle moving up (red on top, blue
# below); a still paddle vanishes from the difference. The 40x40 frame is the same court
# with a quarter of the pixels, the size the agent trains on below.

# %% [markdown]
# ## The network, and sampling a move
#
# One hidden layer of 200 ReLU units and a softmax over the three moves, as in the talk:
# $\pi(\cdot \mid s) = \mathrm{softmax}(W_2\, \mathrm{relu}(W_1 s))$ with $s$ the 1,600
# pixels of a 40x40 difference. The move is **sampled** from $\pi$, not the argmax: "rolling
# a loaded dice".

# %%
pong = FrameDifference(Pong(frame_shape=(40, 40)))
agent = REINFORCE(pong.observation_space, pong.action_space, seed=0)
print(agent.policy)
s, _ = pong.reset(seed=0)
for _ in range(5):
    s, *_ = pong.step(1)
pi = agent.probabilities(s[None])[0]
print("pi(up, stay, down) =", pi.round(3), " (random weights: close to 1/3 each)")
moves = sample_actions(np.tile([0.2, 0.5, 0.3], (10_000, 1)), np.random.default_rng(0))
print("10,000 moves sampled from (0.2, 0.5, 0.3):", np.bincount(moves) / 10_000)

# %% [markdown]
# ## Discounted returns, restarted at every point
#
# After a point, each move of the rally gets the discounted reward
# $G_t = r_t + \gamma G_{t+1}$, and "you restart your discount every time you score a point":
# $G_t = r_t$ where $r_t \ne 0$.

# %%
rewards = np.array([0, 0, 0, 1, 0, 0, 0, 0, -1], dtype=float)
print("rewards          ", rewards)
print("restarted  G (0.9)", discounted_returns(rewards, 0.9).round(3))
print("episodic   G (0.9)", discounted_returns(rewards, 0.9, restart=False).round(3))

# %% [markdown]
# Restarted, the won point's moves get $1, 0.9, 0.81, ...$ and the lost point's
# $-1, -0.9, ...$; episodic, the won point's moves would be blamed for the later loss too.

# %% [markdown]
# ## Normalisation
#
# "Usually you have many steps that led to you losing and only a few ... when you normalise
# them that assigns kind of equal weights". Over a batch, $G \leftarrow (G - \bar G) /
# \mathrm{std}(G)$: early in training nearly every point is lost, yet half the moves get a
# positive weight, those of the long rallies, far from the loss.

# %%
G = normalise_returns(discounted_returns(rewards, 0.9))
print("normalised G:", G.round(2), " mean", G.mean().round(6), " std", G.std().round(6))

# %% [markdown]
# ## The loss and its gradient
#
# Each move's loss is its cross-entropy with the *sampled* move, times that move's return:
#
# $$L = -\sum_t G_t \log \pi(a_t \mid s_t), \qquad
#   \frac{\partial L}{\partial z_t} = \big(\pi(\cdot \mid s_t) - \mathrm{onehot}(a_t)\big)\, G_t .$$
#
# It is the gradient of a classifier trained on its own moves as labels, each row weighted
# by $G_t$: a move with $G_t > 0$ becomes more likely, one with $G_t < 0$ less. A finite-
# difference check of the formula:

# %%
rng = np.random.default_rng(0)
z, a, G = rng.normal(size=(4, 3)), rng.integers(3, size=4), rng.normal(size=4)
loss, grad = policy_gradient_loss(z, a, G)
eps, numeric = 1e-6, np.zeros_like(z)
for i in np.ndindex(z.shape):
    dz = np.zeros_like(z)
    dz[i] = eps
    numeric[i] = (policy_gradient_loss(z + dz, a, G)[0] - policy_gradient_loss(z - dz, a, G)[0]) / (
        2 * eps
    )
print("max |analytic - numeric| =", np.abs(grad - numeric).max())
print(
    "(pi - onehot) G, row 0:",
    grad[0].round(3),
    "=",
    ((softmax(z) - np.eye(3)[a]) * G[:, None])[0].round(3),
)

# %% [markdown]
# ## Training
#
# The talk plays until 20,000 moves are collected, then takes one RMSprop step. tinyrl plays
# 50 games at once (`VectorPong`, one NumPy batch), collects 5,000 moves per update, and
# trains for 8 million moves while its learning rate falls linearly from 0.003 to 0.0003:
# big steps while the agent learns to return the ball, small ones once it plays even, so
# that the last few points' worth of skill are not lost in the noise of a step. On the way
# it records when a stop rule first passed: more than half of the points of its last 10
# games *and* at least 55% of the points of 10 fresh games (a confirmation, retried every
# 10 games). This cell is `tinyrl train reinforce Pong-v0 --seed 11` (FULL mode, about a
# quarter of an hour on one core; FAST mode trains for a few seconds).

# %%
start = time.perf_counter()
run = train_reinforce(
    steps=10_000 if FAST else DEFAULT_STEPS, seed=11, eval_games=2 if FAST else 10, verbose=0
)
print(run.summary())
print(f"{len(run.won)} games, {run.agent.updates} updates, {time.perf_counter() - start:.0f} s")
if len(run.won):
    plot_points_per_game([run.won], [run.history.lengths], title="This run (seed 11)")
    plt.show()

# %% [markdown]
# **What you should see:** points per game climb from about 3 (the random start) to about
# 17 by 3 million moves and 20 by 6 million. In the run written up here (seed 11, FULL
# mode) the stop rule first passed after 4.45 M moves, training went on to 8 M (1,012 s
# of wall clock while another job shared the machine), and the 10 evaluation games won 210
# points and lost 147: 58.8%, the opponent is beaten.

# %% [markdown]
# ## Three fresh seeds
#
# The same job on seeds 41, 42 and 43 (none of them used while choosing the settings: the
# learning-rate decay was tried on seed 5 and on a saved agent of seed 34), saved by
# `tinyrl train reinforce Pong-v0 --seed S` and shipped in
# `tinyrl/data/pong_reinforce_seeds.json`. "10 fresh games" are the job's own evaluation,
# games no confirmation played:

# %%
results = json.loads((resources.files("tinyrl.data") / "pong_reinforce_seeds.json").read_text())
for r in results["runs"]:
    rule = (
        f"the stop rule first passed after {r['beaten_at_moves'] / 1e6:.2f} M moves "
        f"({len(r['confirmations'])} confirmations played)"
        if r["beaten_at_moves"]
        else "the stop rule never passed"
    )
    evaluation = "not evaluated" if r["eval_fraction"] is None else f"{r['eval_fraction']:.1%}"
    print(f"seed {r['seed']}: trained {r['moves'] / 1e6:.2f} M moves ({r['cpu_seconds']} s CPU);")
    print(f"    {rule}; 10 fresh games: {evaluation} of the points won")
plot_points_per_game(
    [np.array(r["won"]) for r in results["runs"]],
    [np.array(r["lengths"]) for r in results["runs"]],
    labels=[f"seed {r['seed']}" for r in results["runs"]],
    title="REINFORCE on Pong-v0 (40x40 frame differences), 3 fresh seeds",
)
plt.show()

# %%
confirmations = [np.array([f for _, f in r["confirmations"]]) for r in results["runs"]]
fig, ax = plt.subplots(figsize=(7, 3))
for r, f in zip(results["runs"], confirmations):
    ax.plot(np.arange(1, len(f) + 1), 100 * f, marker=".", label=f"seed {r['seed']}")
ax.axhline(55, color="0.4", ls="--", label="55%: the rule passes")
ax.axhline(50, color="0.7", ls=":", label="50%: even")
ax.set(xlabel="confirmation (10 fresh games each)", ylabel="points won (%)")
ax.set_title("Every confirmation played until the stop rule first passed")
ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1))
plt.show()

# %% [markdown]
# **What you should see:** all three seeds climb from about 3 points per game (the random
# start) to about 15 by 3 million moves and 19-20 by 6 million, seed 43 first and seed 42
# last. A game ends when one side has 21, so an agent that plays even scores about 19-21
# a game whether it wins or loses it: the last part of the climb, from even to winning, is
# a point or two per game on this plot. The runs took 804, 699 and 838 s of CPU for their
# 8 million moves, 12 to 14 minutes on one core (the wall-clock times in the file are a
# little longer: other jobs shared the machine).
#
# The second plot says what the stop rule measured while the learning rate was still
# high. Confirmations hover below 50% for a long time (seed 41 played 40 of them, from 40%
# to 55%), and the rule first passed after 4.54 M (seed 41), 4.29 M (42) and 2.74 M (43)
# moves. Ten games hold about 370 points, so one fraction has a standard error of about 2.6
# points, and retrying a test until it passes picks a lucky draw: that is why the job does
# not stop there but trains on. The games played after the 8 million moves say where the
# agents are:
#
# | seed | job's 10 fresh games (sampled) | 30 more games, sampled (`play_games(agent, 30, seed=20_000)`) | the same, most likely move (argmax) |
# | --- | --- | --- | --- |
# | 41 | 181 won, 168 lost: 51.9% | 596-529: 53.0%, 19 games of 30 won | 606-473: 56.2%, 22 of 30 |
# | 42 | 208-157: 57.0% | 616-446: 58.0%, 26 of 30 | 616-406: 60.3%, 26 of 30 |
# | 43 | 210-109: 65.8% | 628-368: 63.1%, 28 of 30 | 630-313: 66.8%, 30 of 30 |
#
# All three beat the tracking opponent, seed 41 narrowly. The decaying step and the longer
# training did it together: at a constant learning rate of 0.003, stopped by the rule after
# 2 to 5.3 million moves, seeds 32-34 played it even (48.5%, 51.6% and 52.7% of the points of
# 20 fresh games each; seed 32's confirmations were still at 47-55% after 5 million moves),
# and seed 34's saved agent, trained on at 0.001, went from 51% to 54-58% (20 fresh games a
# probe) after 1.5 million more moves.

# %% [markdown]
# ## Why this takes minutes and Karpathy's took days
#
# Karpathy's NumPy agent needed about three days of Atari Pong on a laptop to reach parity.
# The algorithm is the same; what costs less here, measured by `benchmarks/bench_pong.py`:
#
# | what | Karpathy's agent on Atari | here | factor |
# | --- | --- | --- | --- |
# | input pixels (the first layer does over 99% of the multiplications) | 80x80 = 6,400 | 40x40 = 1,600 | 4x fewer per move |
# | simulator | ALE/Pong-v5 + preprocessing: 144 steps/s (one game, frameskip 4) | VectorPong, 64 games in one NumPy batch: 17,774 moves/s | 123x |
# | moves scored per game (the learning signal) | an Atari point takes a long serve and rally | a point every ~45 moves at first | more points per move |
# | how the network is run | one frame at a time while playing | 50 games' frames in one matrix product, updates on 5,000 moves at once | BLAS instead of Python loops |
#
# The simulator numbers are one run of `python benchmarks/bench_pong.py` on the shared 2-core
# machine while other jobs ran (so only the ratios mean much): one Pong-v0 game at 80x80
# runs 2.9x faster than ALE with the same preprocessing, 64 of them as one batch 42x at 80x80
# and 123x at 40x40. The update itself is not where the time goes: tinyrl's 5,000-move
# update runs at 0.92x the speed of the same network and batch in PyTorch (5,908 against
# 6,442 moves/s). What makes the minutes is the frame size and the batched simulator; the
# opponent matters too: ours leaves more steep shots unanswered than Atari's, so the
# signal "this move won a point" comes sooner.

# %% [markdown]
# ## What the first layer learned
#
# "If you put those weights on a picture, you see how much attention it pays to each pixel":
# column $j$ of $W_1$ is a 40x40 image.

# %%
pong_weight_images(run.agent, n=32)
plt.show()

# %% [markdown]
# **What you should see** (from seed 11's agent after its 8 M moves): speckle, without the
# clean ball traces of the talk's pictures; in several tiles the strongest weights gather
# in the right half of the frame, where the ball comes to the agent's paddle. The weights
# have grown to about four times their initial size nearly everywhere the ball and the
# paddles go (in the three fresh seeds' saved agents, mean |w| 0.084-0.085 against 0.020 at
# the start, a little more in the right half than in the left), but no unit has become a
# clear template at this training length: each weight learns only from the moves in which
# its pixel changed. The bottom row never changes (nothing is drawn there), so its weights
# never get a gradient and keep their initial size (mean |w| 0.022). The talk's clearer
# images came from far longer training.

# %% [markdown]
# ## A rally, and the probability of "up"

# %%
watch = FrameDifference(Pong(frame_shape=(40, 40), render_mode="rgb_array", points_to_win=2))
episode = record_episode(watch, lambda s: run.agent.act(s), seed=5, max_steps=60 if FAST else 600)
show_animation(episode, fps=30, max_frames=20 if FAST else 200)

# %%
seen, p_up = [], []
s, _ = watch.reset(seed=5)
for t in range(150):
    p_up.append(run.agent.probabilities(s[None])[0, 0])
    seen.append(watch.render())
    s, r, terminated, *_ = watch.step(run.agent.act(s))
    if r != 0 or terminated:
        break
plot_rally(np.stack(seen), np.array(p_up), title="P(up) along one rally")
plt.show()

# %% [markdown]
# **What you should see:** with seed 11's agent the rally lasts over 100 steps (the agent
# returns the ball again and again), and P(up) jumps between nearly 0 and nearly 1 from one
# step to the next, with only a few steps in between: the trained policy is almost
# deterministic in most frames and jitters up and down, as the talk says of its own agent.

# %% [markdown]
# ## The same agent on the real Atari Pong
#
# `tinyrl.envs.atari.make_atari_pong()` (needs `pip install ".[atari]"` from the
# repository's root: ale-py ships the game) turns `ALE/Pong-v5`'s 210x160 colour frames into the same grey 80x80 (or 40x40)
# frames and maps moves 0, 1, 2 to the paddle's up, stay and down, so
# `FrameDifference(make_atari_pong(frame_shape=(40, 40)))` trains with the same
# `REINFORCE` (one game at a time: Atari ran 144 steps/s here, 123x slower than the 64
# batched games of VectorPong).
