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
# # 10. Rewards, imitation and curriculum: the racing thesis's three cars compared
#
# The racing thesis (`shared/seeds/003`, chapters 2.1-2.3, 3.3 and 4) trains three cars: one by
# reinforcement learning alone (PPO, notebook 09), one that also imitates recorded laps (GAIL)
# and one taught through three lessons of growing difficulty (a curriculum). It races them
# against human players and concludes that **the curriculum car is the fastest and the
# safest**. This notebook builds the pieces (dense rewards, demonstrations, behavioural
# cloning, GAIL, the curriculum) and then runs the comparison to see whether that holds here.
#
# Code: `tinyrl/agents/demonstrations.py`, `behavioural_cloning.py`, `gail.py` (the math),
# `gail_agent.py`, `curriculum.py`, `race_study.py` (the comparison; `tinyrl race` runs it),
# `tinyrl/plot/race.py` (its figures).

# %%
import os
import pathlib

import tinyrl

FAST = os.environ.get("TINYRL_FAST") == "1"  # set by the test suite: smaller budgets
tinyrl.use_single_threaded_blas()  # 128-128 networks: BLAS threads would only wait

import matplotlib.pyplot as plt
import numpy as np

from tinyrl.agents import BehaviouralCloning, record_demonstrations
from tinyrl.agents.curriculum import next_lesson, smooth
from tinyrl.agents.gail import gail_reward
from tinyrl.agents.race_metrics import race_metrics
from tinyrl.agents.race_study import SCENARIOS, read_csv, run_study, study_table
from tinyrl.agents.run_imitation import train_driver
from tinyrl.agents.run_race import format_table
from tinyrl.envs import RaceTrack
from tinyrl.envs.race_driver import CentreLineDriver
from tinyrl.plot import moving_average
from tinyrl.plot.race import plot_crashes, plot_lap_times, plot_throttle_per_lap

STEPS = 4_096 if FAST else 150_000  # PPO steps of a GAIL or curriculum car (the study's)

# %% [markdown]
# ## Sparse and dense rewards
#
# A **sparse** reward is zero almost everywhere: +1 for finishing a lap, nothing else. An agent
# that drives at random almost never finishes one, so it gets no signal at all about what to
# do better. A **dense** reward "gives a nonzero value to most state/action transitions"
# (chapter 2.1.2): the thesis's racing reward pays $0.005 \times$ throttle every step, $+0.1$
# per checkpoint, $+1$ per lap and $-0.5$ for a crash. Below, the scripted driver's lap of
# track1 under both rewards, and 200 episodes of a random driver.

# %%
env = RaceTrack(track="track1")
driver = CentreLineDriver()
obs, _ = env.reset(seed=0)
dense = []
for _ in range(400):
    obs, r, terminated, truncated, info = env.step(driver.act_env(env))
    dense.append(r)
    if terminated:
        break
dense = np.array(dense)
sparse = np.zeros_like(dense)
sparse[-1] = 1.0 if info["lap"] else 0.0

rng = np.random.default_rng(0)
random_env, nonzero, lap_episodes = RaceTrack(track="track1"), [], 0
for episode in range(5 if FAST else 200):
    random_env.reset(seed=episode)
    rewards = []
    for _ in range(1000):
        _, r, terminated, truncated, info = random_env.step(rng.uniform(-1, 1, 2))
        rewards.append(r)
        if terminated or truncated:
            break
    nonzero.append(np.mean(np.array(rewards) != 0))
    lap_episodes += bool(info["lap"])

fig, ax = plt.subplots(figsize=(6.5, 3))
t = np.arange(1, len(dense) + 1) * 0.1
ax.plot(t, np.cumsum(dense), label="dense: the thesis's reward")
ax.plot(t, np.cumsum(sparse), label="sparse: +1 per lap only")
ax.set(xlabel="seconds into the lap", ylabel="return so far", title="The scripted lap of track1")
ax.legend()
plt.tight_layout()
plt.show()
print(f"random driver: {np.mean(nonzero):.0%} of its steps earn a dense reward; "
      f"{lap_episodes} of {len(nonzero)} episodes finish a lap (the only sparse reward)")  # fmt: skip

# %% [markdown]
# **What you should see:** the dense return climbs in steps of 0.1 at each of the 11
# checkpoints, with a slope from the throttle term between them, and jumps by 1 at the end of
# the lap, to 3.1; the sparse return is flat at 0 for 19.8 s and then jumps to 1. The random
# driver earns a dense reward on 50 % of its steps (whenever its throttle is positive) and
# finishes no lap in 200 episodes: under the sparse reward it would get no signal at all.
#
# ## Demonstrations and behavioural cloning
#
# The thesis recorded itself driving 7 laps of its first generated track. Here the scripted
# `CentreLineDriver` (pure pursuit of a line round the obstacles; it knows the track, which no
# learned driver does) drives 7 laps of `random1`, and every (observation, action) pair is
# kept. **Behavioural cloning** fits a policy $\pi_\theta(s)$ to them by least squares,
# $L = \frac{1}{2N}\sum_t \lVert \pi_\theta(s_t) - a_t \rVert^2$, with the last 20 % of the
# recording held out and early stopping.
#
# The catch is **compounding error**: the clone only saw states on the expert's line. A small
# mistake takes it off the line, into states it never saw, where its mistakes grow. **Noise
# injection** (DART, Laskey et al. 2017) records the expert while noise $\mathcal N(0, 0.2^2)$
# is added to the actions the car receives, but keeps the expert's own (corrective) action as
# the label: the recording then shows how to get back to the line.

# %%
plain = record_demonstrations(laps=2 if FAST else 7)
noisy = record_demonstrations(laps=2 if FAST else 7, noise=0.2)
print(f"plain: {len(plain)} pairs, noisy: {len(noisy)} pairs (observations "
      f"{plain.observations.shape[1]} rays, actions throttle and steering)")  # fmt: skip
bc_seeds = [2] if FAST else [2, 3, 4, 5, 6]  # note-17's fresh seeds for this measurement
bc_laps, bc_max = (1, 50) if FAST else (3, 1000)
clone_laps = {}
for name, demos in (("plain", plain), ("noise 0.2", noisy)):
    for seed in bc_seeds:
        space = RaceTrack().observation_space, RaceTrack().action_space
        clone = BehaviouralCloning(*space, epochs=3 if FAST else 200, seed=seed)
        clone.fit(demos)
        for track in ("random1", "track3"):
            m = race_metrics(clone, track, laps=bc_laps, max_lap_steps=bc_max)
            clone_laps[name, track, seed] = m.completed

fig, axes = plt.subplots(1, 2, figsize=(8, 3), sharey=True)
for ax, track in zip(axes, ("random1", "track3")):
    for j, name in enumerate(("plain", "noise 0.2")):
        done = [clone_laps[name, track, s] for s in bc_seeds]
        ax.bar(np.arange(len(bc_seeds)) + 0.4 * j, done, 0.4, label=name)
    ax.set_xticks(np.arange(len(bc_seeds)) + 0.2, [f"seed {s}" for s in bc_seeds])
    ax.set(title=f"{track} ({'the recorded track' if track == 'random1' else 'unseen'})",
           ylabel=f"laps finished of {bc_laps}")  # fmt: skip
axes[1].legend()
plt.tight_layout()
plt.show()

# %% [markdown]
# **What you should see:** on random1, the very track it was shown, a clone of the plain
# recording finishes its 3 laps for only 2 of the 5 seeds (4 and 6); the others crash out or
# stall off the line, and on the unseen track3 none of the 5 finishes. The noisy recording's
# clones finish all 3 laps on both tracks for all 5 seeds.
# The validation loss is about 0.001 in both cases: the regression is fine, the states are
# the problem. The thesis's "it copies the trajectories of track X and drives badly
# elsewhere" is worse here: without noise it does not reliably drive track X either.
#
# ## GAIL: a discriminator's opinion as a reward
#
# **GAIL** (Ho and Ermon 2016) trains a second network, the discriminator $D(s, a)$, to tell
# the expert's pairs ($D \to 1$) from the policy's ($D \to 0$), by binary cross-entropy. The
# policy is rewarded for pairs the discriminator takes for the expert's, and the thesis adds
# this to the environment's reward with a weight of 0.2:
#
# $$r_t = 1.0 \cdot r^{\text{env}}_t + 0.2 \cdot \bigl(-\log(1 - D(s_t, a_t))\bigr).$$
#
# $-\log(1-D)$ is ML-Agents' form (the thesis's trainer): it is $\ge 0$ and grows with $D$.
# The other textbook form, $\log D$, is $\le 0$: it would pay the car to end its episodes early.

# %%
D = np.linspace(0.01, 0.99, 99)
fig, ax = plt.subplots(figsize=(5.5, 3))
ax.plot(D, gail_reward(D, strength=0.2), label=r"$0.2\cdot(-\log(1-D))$ (used)")
ax.plot(D, 0.2 * np.log(D), "--", label=r"$0.2\cdot\log D$ (not used)")
ax.axhline(0.0136, color="k", lw=0.8, ls=":", label="env reward per step, expert's lap")
ax.set(xlabel="D(s, a): the discriminator's P(expert)", ylabel="reward per step")
ax.legend(fontsize=8)
plt.tight_layout()
plt.show()

demo_laps = 1 if FAST else 7
gail_car, gail_history, _, _ = train_driver("gail", steps=STEPS, seed=0, demo_laps=demo_laps)
metrics = gail_history.metrics
steps_at = np.cumsum(gail_history.lengths)  # steps of all 16 cars at each episode's end
fig, ax = plt.subplots(figsize=(6.5, 3))
for name in ("gail_expert_estimate", "gail_policy_estimate"):
    logged = np.isfinite(metrics[name])
    ax.plot(steps_at[logged], metrics[name][logged], ".-", label=name)
ax.set(xlabel="environment steps (16 cars)", ylabel="mean D", title="The discriminator")
ax.legend()
plt.tight_layout()
plt.show()

# %% [markdown]
# **What you should see:** the two reward curves cross zero in opposite directions. At $D = 1/2$
# (the discriminator cannot tell) the GAIL reward is $0.2 \log 2 = 0.14$ per step, ten times the
# dense reward the expert itself earns per step (0.0136, the dotted line): the "minor weight"
# of the thesis is not minor per step (the dotted line is barely above 0 at this scale). In
# training, both estimates start at 0.49; within 30,000 steps the expert estimate rises to
# about 0.8 and the policy estimate falls to about 0.25, and they stay there (0.75 and 0.23 at
# 150,000 steps): the discriminator wins, the policy does not come to look like the expert in
# this budget. (The thesis's graphs show the GAIL reward per episode increasing; here the
# discriminator's estimates are the clearer signal.)
#
# ## Curriculum: three lessons
#
# The thesis's lessons change what the car's rays see and what it may crash into:
# `config_number` 0, walls only; 1, walls and obstacles; 2, walls, obstacles and other cars.
# Its curriculum file switches on `measure: progress` (steps so far / the step budget) at
# thresholds 0.33 and 0.66, after at least `min_lesson_length: 100` episodes in a lesson, the
# measure smoothed ($\tilde m_k = 0.25\,\tilde m_{k-1} + 0.75\,m_k$, ML-Agents'). First the rule
# alone, on a made-up run with 40 episodes every 10 % of the budget:

# %%
lesson, smoothed, in_lesson, trace = 0, 0.0, 0, []
for progress in np.linspace(0.0025, 1.0, 400):  # 400 episode ends
    smoothed = smooth(smoothed, progress)
    in_lesson += 1
    new = next_lesson(lesson, smoothed, (0.33, 0.66), in_lesson, 100)
    if new != lesson:
        lesson, in_lesson = new, 0
    trace.append(lesson)
print(
    "lesson changes at progress",
    [float(0.0025 * (i + 2)) for i in np.flatnonzero(np.diff(trace))],
)

cl_car, cl_history, _, cl_extras = train_driver("curriculum", steps=STEPS, seed=0)
fig, ax = plt.subplots(figsize=(6.5, 3))
steps_at = np.cumsum(cl_history.lengths)
ax.plot(steps_at, moving_average(cl_history.returns, 100), label="return (mean of 100)")
for step, _, lesson in cl_extras["switches"][1:]:
    ax.axvline(step, color="k", ls="--", lw=0.8)
    ax.annotate(f"lesson {lesson}", (step, ax.get_ylim()[1]), fontsize=8, va="top")
for share in (0.33, 0.66):
    ax.axvline(share * STEPS, color="tab:red", ls=":", lw=0.8)
ax.set(xlabel="environment steps (16 cars)", title="Curriculum: switches (--), thresholds (:)")
ax.legend()
plt.tight_layout()
plt.show()
print("switches (step, lesson):", cl_extras["switches"])

# %% [markdown]
# **What you should see:** the rule switches at progress 0.3325 and 0.6625, the first episode
# ends at which the smoothed measure (lagging a little) is above 0.33 and 0.66; 100 episodes
# had passed long before each. In the real run
# (seed 0) the return (mean of the last 100 episodes) climbs from -0.4 to about 3.5, with a
# dip at 72,000 steps, and the dashed switch lines sit just after the dotted thresholds:
# lesson 1 at 50,848 steps (episode 121), lesson 2 at 99,296, the thesis's schedule. It is
# not guaranteed: lesson 2 needs 100 finished episodes in lesson 1, and in the study below
# three of the five curriculum cars reached it only at 125,000-135,000 steps and one never
# did. At 100,000 steps (note-17) lesson 1 came at 38,880 steps, bound by the 100 episodes.
#
# ## The comparison
#
# The thesis (chapter 4) races 5 cars of each kind and its players 7 laps on three scenarios,
# on seen and unseen tracks, and averages each metric over the 7 laps, then the 5 cars, then the
# 3 scenarios. `tinyrl race` does the same with fresh seeds (100-104), the scripted driver
# standing in for the players (`race_study.py`'s docstring says how the scenarios are mapped:
# here a scenario is a pair of one seen and one unseen track, and each car races alone). SD and
# CV are over the 5 cars of a kind; "finished" is the share of the 7 x 3 laps offered that
# the kind's cars finished (the means are over finished laps only, so read them together).
#
# In FAST mode this cell runs a tiny study (one car per kind, 2 laps of one scenario, hardly
# trained); otherwise it loads the laps of the full study
# (`tinyrl race --out notebooks/data/race_study`, 150,000 steps per car, about 25 min of CPU)
# from `data/race_study/laps.csv` rather than re-running it.

# %%
saved = pathlib.Path(tinyrl.__file__).parents[1] / "notebooks/data/race_study/laps.csv"
if FAST or not saved.exists():
    records, cars = run_study(seeds=(100,), steps=512, scenarios=SCENARIOS[:1], laps=1,
                              workers=1, max_lap_steps=250, demo_laps=1)  # fmt: skip
    table = study_table(records, laps=1)
else:
    records = read_csv(saved)
    table = study_table(records, laps=7)
print(format_table(table))
fig, axes = plt.subplots(1, 2, figsize=(12, 3.8))
plot_lap_times(table, axes[0])
plot_crashes(table, axes[1])
plt.tight_layout()
plt.show()
for group in ("seen", "unseen"):
    plot_throttle_per_lap(records, group)
    plt.tight_layout()
    plt.show()

# %% [markdown]
# **What you should see** (the full study, `tinyrl race`, 150,000 steps per car, seeds 100-104):
#
# | kind | tracks | finished | lap time s (SD) | full throttle | crashes / lap (SD) |
# | --- | --- | --- | --- | --- | --- |
# | scripted | seen / unseen | 100 % / 100 % | 26.9 / 34.9 | 93 % / 79 % | 0 / 0 |
# | RL | seen / unseen | 20 % / 27 % | 27.8 (2.9) / 30.2 (0.4) | 94 % / 97 % | 0.25 (0.35) / 0 |
# | IL | seen / unseen | 40 % / 53 % | 29.2 (2.8) / 33.2 (1.3) | 98 % / 95 % | 0.28 (0.25) / 0 |
# | CL | seen / unseen | 0 % / 0 % | - | - | - |
#
# The curriculum cars finished **none** of their 210 laps: in their races they stood almost
# still (82 % of the steps at throttle $\le 0.1$) until the 100-second limit. The race drives
# each learned car's *mean* action; the curriculum car of seed 100 has a mean throttle of -1
# (full reverse) on an open road, and moves in training only through the sampling noise.
# Drawing its actions from its policy instead, it laps 4 of the 6 tracks (40-55 s a lap,
# 2-9 crashes in 7 laps): `tinyrl race --sample` races every car that way. Two of the 5 RL
# cars lap (seeds 102 on 3 tracks, 104 on 4), the other three stall or crash in a loop at one
# place (768 crashes in the RL races that did not finish); three of the 5 GAIL cars lap
# (seed 103 on all six tracks). The laps that are driven are at 94-98 % full throttle and
# nearly crash-free; track by track they are about as fast as the scripted driver's or faster
# (random8: RL 30.2 s, IL 31.2 s, scripted 32.6 s; track3, lapped only by IL: 40.2 s against
# 39.5 s). So here "curriculum is best" does not hold: at 150,000 steps a car (the
# thesis trained 1.5 million) the curriculum is the worst, imitation the most reliable, and
# reinforcement learning alone the fastest where it finishes. The lap-time means are over the
# laps each kind finished, different tracks for different kinds: compare them only with the
# "finished" column beside them. The figures: bars with one SD over the cars (the CL bars are
# empty), and the throttle shares of each lap, the same from lap 1 to lap 7 (a greedy driver
# on a fixed track repeats its lap).
#
# **Try it:** `tinyrl race --steps 300000` (twice the budget: does the curriculum reach lesson
# 2, and do the GAIL cars start to lap?); `GAILConfig.thesis(strength=0.02)` (a GAIL reward
# that really is minor per step); a curriculum with `min_lesson_length=10`.
# The exercise (`exercises/10_imitation_curriculum.ipynb`) has you write the cloning loss
# step, the GAIL reward and the lesson switch.
