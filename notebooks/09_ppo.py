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
# # 9. Proximal policy optimisation: continuous actions, GAE, parallel actors, a racing car
#
# The racing thesis (`shared/seeds/003`, chapter 3.2.5) trains a car that sets its throttle and
# its steering, two real numbers in $[-1, 1]$, with **PPO**: a policy-gradient method with a
# clipped objective. This notebook builds it up: why policy gradients for continuous actions,
# the Gaussian policy, generalised advantage estimation (GAE), the clipped objective, PPO on
# gymnasium's Pendulum, and then the thesis's car with 16 distance sensors.
#
# Code: `tinyrl/agents/ppo.py` (the math on its first screen, then the agent),
# `tinyrl/agents/ppo_config.py` (`PPOConfig.thesis()`: the thesis's configuration),
# `tinyrl/agents/vector_training.py` (the loop over parallel copies), `tinyrl/envs/racetrack.py`
# (the car).

# %%
import json
import os
import time
from importlib import resources

import tinyrl

FAST = os.environ.get("TINYRL_FAST") == "1"  # set by the test suite: smaller budgets
tinyrl.use_single_threaded_blas()  # 64-64 networks: BLAS threads would only wait

import matplotlib.pyplot as plt
import numpy as np

from tinyrl.agents import PPO, PPOConfig, make_vector_env, train_ppo
from tinyrl.agents.ppo import (
    clipped_surrogate,
    clipped_surrogate_gradient,
    gae,
    gaussian_entropy,
    gaussian_log_prob,
)
from tinyrl.envs import make
from tinyrl.plot import frame_strip, moving_average, record_episode, show_animation

# %% [markdown]
# ## Why policy gradients for continuous actions
#
# DQN picks $\arg\max_a Q(s, a)$ over a handful of actions. With a throttle in $[-1, 1]$ there
# are infinitely many actions, and the max becomes an optimisation problem at every step. A
# **policy-gradient** method learns the policy itself, $\pi_\theta(a|s)$, and moves $\theta$
# along the gradient of the expected return ("evaluate the gradient ... and make a small step
# towards that direction", the thesis): actions that turned out better than expected
# (advantage $A > 0$) are made more likely, worse ones less likely.
#
# For a real-valued action the policy is a **Gaussian**, $a \sim \mathcal N(\mu_\theta(s),
# \sigma^2)$: a network gives the mean, and $\log\sigma$ is one learned number per action
# dimension (the same in every state). Its log-density and entropy have closed forms:
#
# $$\log\pi(a|s) = \sum_j -\frac{(a_j-\mu_j)^2}{2\sigma_j^2} - \log\sigma_j - \tfrac12\log 2\pi,
# \qquad H = \sum_j \log\sigma_j + \tfrac12 \log(2\pi e).$$
#
# The environment's action has bounds; tinyrl **clips** the sample to them and keeps the
# unclipped sample for the log-probability (ML-Agents and Stable-Baselines3 do the same).
# Squashing with tanh instead would change the density and lose the closed-form entropy.

# %%
log_std = np.array([np.log(0.6)])
mu = np.array([[1.5]])
a = np.linspace(-4, 4, 400)[:, None]
density = np.exp(gaussian_log_prob(a, mu, log_std))
rng = np.random.default_rng(0)
samples = mu[0, 0] + 0.6 * rng.standard_normal(5000)
fig, ax = plt.subplots(figsize=(6, 3))
ax.plot(a[:, 0], density, label=r"$\pi(a|s)$: $\mu = 1.5$, $\sigma = 0.6$")
ax.hist(np.clip(samples, -2, 2), bins=80, density=True, alpha=0.4, label="clip(sample, -2, 2)")
ax.axvline(2, color="k", lw=0.8, ls="--")
ax.set_ylim(0, 1.5)  # the spike of clipped samples at 2 goes far higher
ax.set_xlabel("action a (Pendulum's torque, bounds +-2)")
ax.legend(fontsize=8)
plt.tight_layout()
plt.show()
print(f"entropy {gaussian_entropy(log_std):.3f} nats; share of samples clipped to 2: "
      f"{np.mean(samples > 2):.1%}")  # fmt: skip

# %% [markdown]
# **What you should see:** the bell curve centred at 1.5, and the clipped samples piling up in a
# spike at the bound 2 (cut off at the top of the plot; about 20 % of them): the environment
# gets 2, the policy's gradient still sees where the sample really fell.
#
# ## Generalised advantage estimation
#
# The advantage $A_t$ says how much better step $t$ went than the value network expected. GAE
# mixes the one-step TD error with longer returns:
#
# $$\delta_t = r_t + \gamma(1 - \text{terminated}_t) V(s_{t+1}) - V(s_t), \qquad
# A_t = \delta_t + \gamma\lambda(1 - \text{done}_t) A_{t+1}.$$
#
# $\lambda = 0$ is the TD error alone (low variance, biased by $V$), $\lambda = 1$ the whole
# return minus $V$ (unbiased, noisy); the thesis uses 0.95. **terminated** (the car crashed) means
# $s_{t+1}$ is worth 0; **truncated** (the 1000-step limit) means $V(s_{t+1})$ still counts,
# but the trace stops there, because the next row is a new episode.

# %%
T = 12
rewards = np.full(T, 0.1)
rewards[5] = -0.5  # a crash at step 5: terminated
values, next_values = np.full(T, 0.5), np.full(T, 0.5)
terminated, truncated = np.zeros(T, bool), np.zeros(T, bool)
terminated[5], truncated[T - 1] = True, True
fig, ax = plt.subplots(figsize=(7, 3))
for lam in (0.0, 0.95, 1.0):
    A = gae(rewards, values, next_values, terminated, truncated, 0.99, lam)
    ax.plot(A, "o-", label=rf"$\lambda$ = {lam}")
ax.axvline(5, color="r", lw=0.8, ls="--")
ax.set_xlabel("step t (crash at t = 5, time limit at t = 11)")
ax.set_ylabel("$A_t$")
ax.legend(fontsize=8)
plt.tight_layout()
plt.show()

# %% [markdown]
# **What you should see:** with $\lambda = 0$ only the crash step is negative ($-0.5 - 0.5 =
# -1$) and every other step has the small TD error $0.1 + 0.99 \cdot 0.5 - 0.5 = 0.095$; with
# $\lambda = 0.95$ or 1 the steps before the crash share the blame, more the closer they are.
# After the crash the advantages are positive, the 0.095s of the later steps added up along
# the trace, which ends at the time limit (step 11 is its own delta again); none of the crash
# leaks into them, because the trace stops at an episode's end.
#
# ## The clipped objective
#
# With the ratio $r_t = \pi_\theta(a_t|s_t) / \pi_{\theta_{old}}(a_t|s_t)$ of the new policy to
# the one that collected the data, the thesis's equation (23):
#
# $$L^{CLIP}(\theta) = \min\big(r_t A_t,\ \text{clip}(r_t, 1-\epsilon, 1+\epsilon) A_t\big)
#  = \min\big(r_t A_t,\ g(\epsilon, A_t)\big),\quad
# g(\epsilon, A) = \begin{cases}(1+\epsilon)A & A \ge 0\\ (1-\epsilon)A & A < 0\end{cases}$$

# %%
eps = 0.2
ratio = np.linspace(0.0, 2.0, 401)
fig, axes = plt.subplots(1, 2, figsize=(9, 3.2), sharey=False)
for ax, A in zip(axes, (1.0, -1.0)):
    adv = np.full_like(ratio, A)
    ax.plot(ratio, clipped_surrogate(ratio, adv, eps), lw=2.5, label="$L^{CLIP}$")
    ax.plot(ratio, ratio * A, "k:", lw=1, label="$r A$ (unclipped)")
    ax.plot(ratio, clipped_surrogate_gradient(ratio, adv, eps), "C3--", lw=1.2,
            label=r"$\partial L^{CLIP} / \partial r$")  # fmt: skip
    ax.axvline(1 - eps, color="grey", lw=0.6)
    ax.axvline(1 + eps, color="grey", lw=0.6)
    ax.set_title(f"A {'> 0' if A > 0 else '< 0'}")
    ax.set_xlabel("ratio r")
axes[0].legend(fontsize=8)
plt.tight_layout()
plt.show()

# %% [markdown]
# **What you should see:** the thesis's two plots. For $A > 0$ the objective grows with $r$ up to
# $1 + \epsilon$ and is flat after it: its gradient (red) drops to 0 there, so nothing is gained
# by making a good action much more likely than the old policy did. For $A < 0$ it is flat
# below $1 - \epsilon$. On the other side of each plot the gradient is untouched: a step that
# *undoes* a move in the wrong direction is never blocked.
#
# PPO collects a buffer of steps with $\pi_{\theta_{old}}$, computes the advantages, and then
# makes several passes (epochs) of minibatch gradient steps on
# $-L^{CLIP} - \beta H + c_V (V(s) - R)^2$ (the entropy bonus $\beta$ keeps the policy
# exploring; the value network regresses on the GAE returns $R_t = A_t + V(s_t)$).
#
# ## PPO on Pendulum (gymnasium's)
#
# Swing a pendulum up and hold it: the torque is continuous in $[-2, 2]$; the reward is
# $-(\theta^2 + 0.1\dot\theta^2 + 0.001 u^2)$ per step, 200 steps per episode, so a return of
# about $-200$ or better means it swings up within a few steps and stays up. Four copies of the
# environment run side by side in gymnasium's `SyncVectorEnv` (the lecture's parallel actors).
# `train_ppo` is what `tinyrl train ppo Pendulum-v1` runs.

# %%
pendulum_steps = 2_048 if FAST else 200_000
start = time.perf_counter()
run = train_ppo(
    "Pendulum-v1", steps=pendulum_steps, seed=11, verbose=0, final_episodes=2 if FAST else 20
)
print(run.summary("Pendulum-v1"))
history = run.history
fig, ax = plt.subplots(figsize=(7, 3.2))
ax.plot(np.cumsum(history.lengths), history.returns, ".", ms=2, alpha=0.3)
ax.plot(np.cumsum(history.lengths), moving_average(history.returns, 40), lw=2,
        label="training episodes (40-episode mean)")  # fmt: skip
if run.checkpoints is not None and run.checkpoints.scores:  # FAST mode takes none
    steps_at, scores = np.array(run.checkpoints.scores).T
    ax.plot(steps_at, scores, "o", ms=4, color="tab:green", label="checkpoint: validation mean")
    ax.plot(run.checkpoints.best_steps, run.checkpoints.best_score, "*", ms=14,
            color="tab:red", label="the one kept")  # fmt: skip
ax.axhline(-200, color="k", lw=0.8, ls="--")
ax.set_xlabel("environment steps (all copies)")
ax.set_ylabel("episode return")
ax.set_title("PPO on Pendulum-v1 (seed 11)")
ax.legend(loc="lower right", fontsize=8)
plt.tight_layout()
plt.show()

# %% [markdown]
# **What you should see:** the returns start near $-1200$ (the pendulum hangs and spins at
# random) and climb as the policy learns to swing up. In the run written up here (seed 11,
# FULL mode, 99 s) the 40-episode mean passes $-1000$ at about 45,000 steps and $-250$ at
# about 70,000, then stays between about $-150$ and $-200$. The episodes form bands (near
# $-130$, $-250$ and lower): from most starting angles the policy swings the pendulum up
# at once, from some it needs an extra swing. The green dots are the job's checkpoints:
# every 10,000 steps from 60,000 on, the greedy policy's mean over 20 *validation*
# episodes (starts seeded `seed + 3000`, which neither training nor the final test uses);
# all 15 lie between $-157$ and $-151$, and the job keeps the best (the star, 150,400
# steps) instead of the last network. Its 20 test episodes average $-170 \pm 119$. The
# dashed line is $-200$.
#
# ## Exploration that follows the state
#
# The preset explores with gSDE (`sde_sample_freq=4`, rl-baselines3-zoo's Pendulum entry,
# `tinyrl/agents/gsde.py`): instead of fresh noise at every step, the noise is
# $\phi(s) E$, the policy's last hidden layer times a random matrix $E$ that is redrawn every
# 4 steps, so neighbouring states get neighbouring pushes and a swing can build up. The same
# job on five fresh seeds (41-45, never used while choosing the settings: gamma and the
# checkpoints were chosen on seeds 0-4), with and without it, shipped in
# `tinyrl/data/pendulum_ppo_seeds.json`:

# %%
pendulum_runs = json.loads((resources.files("tinyrl.data") / "pendulum_ppo_seeds.json").read_text())
fig, ax = plt.subplots(figsize=(7, 3))
for kind, colour in (("gSDE", "tab:blue"), ("plain Gaussian", "tab:orange")):
    runs = [r for r in pendulum_runs["runs"] if r["kind"] == kind]
    curves = np.array([moving_average(np.array(r["returns"]), 40) for r in runs])
    steps = 200 * (np.arange(curves.shape[1]) + 1)  # every episode is 200 steps
    low, mid, high = np.percentile(curves, [25, 50, 75], axis=0)
    ax.plot(steps, mid, color=colour, label=f"{kind}: median of {len(runs)} seeds")
    ax.fill_between(steps, low, high, color=colour, alpha=0.25, lw=0)
    kept = ", ".join(f"{r['final']:.0f}" for r in runs)
    last = ", ".join(f"{r['last']:.0f}" for r in runs)
    seeds = f"{runs[0]['seed']}-{runs[-1]['seed']}"
    print(f"{kind}, seeds {seeds}, greedy mean of 20 test episodes:")
    print(f"    the checkpoint kept: {kept}\n    the last network:    {last}")
ax.axhline(-200, color="k", lw=0.8, ls="--")
ax.set(xlabel="environment steps (all copies)", ylabel="episode return (40-episode mean)")
ax.set_title("PPO on Pendulum-v1: median and interquartile band, 5 fresh seeds")
ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1))
plt.show()

# %% [markdown]
# **What you should see:** with gSDE the median passes $-400$ at about 60,000 steps, with
# the plain Gaussian at about 85,000: the state-dependent noise finds the swing sooner.
# Both medians reach about $-200$ by 110,000 steps and end near $-170$, the bands narrow.
# The band hides one seed: with the plain Gaussian seed 44 stays on a plateau (its kept
# checkpoint $-487$, its last network $-641$). With gSDE all five seeds end better than
# $-200$ (kept checkpoints $-127$ to $-177$), so on these fresh seeds PPO meets "$-200$ or
# better on 4 of 5 seeds within 200k steps"; the plain Gaussian meets it on exactly 4.
# The checkpoint kept moved gSDE's test means by at most 6 points against the last
# network: here it is a guard against a late collapse, not where the result comes from.
# What changed the result is gamma: with the zoo's $\gamma = 0.9$ the same job on seeds
# 31-35 ended at $-158$ to $-258$ (1 of 5 at $-200$), and seed 11 rose to $-300$ and fell
# back to $-639$. One reading, not tested here: with a horizon of about 50 steps
# ($\gamma = 0.98$) instead of 10, the value of a state at the bottom of a swing includes
# the reward of holding the pendulum up.
#
# ## Parallel actors: copies in processes
#
# The same vector-env interface runs its copies one after another in this process
# (`backend="sync"`) or each in its own process (`backend="async"`, gymnasium's
# `AsyncVectorEnv`): the lecture's parallel actors. Steps per second while PPO acts:

# %%
for backend in ("sync",) if FAST else ("sync", "async"):  # FAST: no processes to start
    for n in (1, 2):
        envs = make_vector_env("Pendulum-v1", n, backend=backend)
        agent = PPO(envs.single_observation_space, envs.single_action_space, seed=0)
        obs, _ = envs.reset(seed=0)
        steps = 100 if FAST else 8_000
        start = time.perf_counter()
        for _ in range(steps // n):
            obs, *_ = envs.step(agent.act_batch(obs))
        rate = steps / (time.perf_counter() - start)
        envs.close()
        print(f"{backend:5s}  copies {n}  processes {n if backend == 'async' else 1}: "
              f"{rate:7.0f} steps/s")  # fmt: skip

# %% [markdown]
# **What you should see:** two copies in *one* process give nearly twice the steps per second
# of one copy (320 -> 622 in the run written up in `note-16a.md`): Pendulum's step is so cheap
# that most of the time goes into the policy's forward pass and Python's overhead, paid once per
# vector step whatever the number of copies. Two *processes* gave no gain here (316 steps/s): each
# step now sends the actions and observations between processes, which costs more than
# Pendulum's step. Processes pay when one environment step is expensive: for RaceTrack (16 rays
# cast against every wall, a few milliseconds per step) two processes ran 1.6x faster than one
# (196 against 123 steps/s, `benchmarks/bench_ppo.py --throughput`), on a machine whose cores
# were shared with other jobs.
#
# ## The car: 16 rays, throttle and steering
#
# `RaceTrack-v0` is the thesis's car in NumPy: 16 rays of length 20 at 0, ±10, ±20, ±45, ±90,
# ±135, ±160, ±170 and 180 degrees return the distance to the nearest wall or obstacle; a
# reading under 1.3 is a crash. The reward is the thesis's: $-0.5$ and the episode ends on a
# crash, $+0.005\cdot$throttle when the throttle is positive, $+0.1$ per checkpoint, $+1$ and
# the end for a lap. The car sees *only* the 16 numbers: no map, no position.

# %%
env = make("RaceTrack-v0", track="track1", render_mode="rgb_array")
obs, _ = env.reset(seed=0)
for _ in range(30):
    obs, reward, terminated, truncated, info = env.step(np.array([0.6, 0.0]))
plt.figure(figsize=(4, 4))
plt.imshow(env.render())
plt.axis("off")
plt.title("track1 and the car's rays after 30 steps")
plt.show()
print("ray readings:", np.round(obs, 1))

# %% [markdown]
# ## Training the car
#
# `PPOConfig.thesis()` is the thesis's `trainer_config.yaml`: batch 1024, buffer 10240,
# $\epsilon$ 0.2, $\beta$ 1e-3, $\lambda$ 0.95, $\gamma$ 0.99, learning rate 3e-4 decaying
# linearly, 3 epochs, two hidden layers of 128, time horizon 64, normalised inputs. It makes only
# 30 gradient steps per 10,240 environment steps (3 epochs of 10 batches of 1024): after 300,000
# steps, 870 Adam steps at a learning rate of at most 3e-4, its $\log\sigma$ had hardly moved
# from 0 and its mean action barely pressed the throttle (the thesis trained 1.5 million steps
# per brain). `tinyrl train ppo RaceTrack-v0` therefore uses PPO's usual defaults
# (`PPOConfig()`: buffer 2048, minibatches of 64, 10 epochs, 320 gradient steps per buffer).
# Sixteen cars drive at once (`VectorRaceTrack`, one set of NumPy operations for all of them)
# on the seen tracks; the evaluation drives tracks the car has never seen.

# %%
print("the thesis's:", PPOConfig.thesis())
print("used here:   ", PPOConfig())
car_steps = 1_024 if FAST else 150_000
fast = {"env_kwargs": {"track": "seen", "max_episode_steps": 50}} if FAST else {}
car = train_ppo("RaceTrack-v0", steps=car_steps, seed=0, verbose=0, final_episodes=4, **fast)
print(car.summary("RaceTrack-v0"))
h = car.history
fig, ax = plt.subplots(figsize=(6, 3))
ax.plot(np.cumsum(h.lengths), moving_average(h.returns, 100))  # episodes of all 16 cars
ax.set_xlabel("environment steps (16 cars)")
ax.set_ylabel("episode return (mean of 100)")
ax.set_title("PPO on RaceTrack-v0, seen tracks")
plt.tight_layout()
plt.show()

# %% [markdown]
# **What you should see:** the mean return of the episodes rises from about 0 (cars crash after
# a few checkpoints) to almost 3 by 125,000 steps, when about 3 in 4 episodes end with a lap
# (+1, plus 0.1 per checkpoint); $\log\sigma$ of the steering falls to about $-0.3$ while that of
# the throttle stays near 0.
#
# ## Seen and unseen tracks

# %% [markdown]
# The thesis's metrics (chapter 4), over 7 laps of each track: lap time, the share of the lap
# at full (0.9-1), medium (0.5-0.9) and low (0.1-0.5) throttle, and crashes per lap; during
# this evaluation a crash restarts the car at its last checkpoint and the lap's clock runs on.
# The scripted centre-line driver (`CentreLineDriver`, the stand-in for the thesis's human
# player) is the yardstick.

# %%
from tinyrl.agents.race_metrics import race_table
from tinyrl.envs.race_driver import CentreLineDriver

laps = 1 if FAST else 7
max_lap = 30 if FAST else 3000  # steps before an unfinished lap stops the race


def show(rows, who):
    print(f"{who}:")
    print(f"  {'track':9s} {'laps':>4s} {'lap time s':>10s} {'full':>6s} {'medium':>7s} "
          f"{'low':>6s} {'crashes/lap':>11s}")  # fmt: skip
    for r in rows:
        print(f"  {r['track']:9s} {r['laps']:4d} {r['lap_time']:10.1f} {r['full_throttle']:6.0%} "
              f"{r['medium_throttle']:7.0%} {r['low_throttle']:6.0%} "
              f"{r['crashes_per_lap']:11.2f}")  # fmt: skip


for split in ("seen", "unseen"):
    show(race_table(car.agent, split, laps=laps, max_lap_steps=max_lap), f"PPO car, {split} tracks")
show(race_table(CentreLineDriver(), "unseen", laps=laps, max_lap_steps=max_lap),
     "centre-line driver, unseen tracks")  # fmt: skip

# %% [markdown]
# **What you should see:** the greedy car (the mean of the Gaussian) laps three of the four unseen
# tracks in about 30 s a lap, 91-98 % of it at full throttle, with 0 to 1 crashes per lap; on
# track3, the hand-made one with tight turns, it does not finish a lap. The centre-line driver
# is slower (30-40 s) but never crashes. (3-lap races, from the 150,000-step run of seed 0;
# `note-16a.md` has the numbers.)
#
# ## A lap

# %%
lap_env = make("RaceTrack-v0", track="random8", render_mode="rgb_array")
episode = record_episode(lap_env, car.agent, seed=0, max_steps=60 if FAST else 1000)
print(episode)
frame_strip(episode, n=6, title="the PPO car on random8 (unseen)")
plt.show()
show_animation(episode, fps=20, max_frames=20 if FAST else 150, title="PPO car, random8")

# %% [markdown]
# **Try it:** `PPOConfig.thesis(beta=0)` (no entropy bonus), `time_horizon=None`, or
# `epsilon=0.05`; or train on `track="track1"` only and watch it fail on the unseen tracks.
# The exercise (`exercises/09_ppo.ipynb`) has you write GAE, $L^{CLIP}$ and its gradient.
