"""tinyrl's PPO against Stable-Baselines3's PPO on gymnasium's Pendulum-v1; parallel actors.

    PYTHONPATH=. /work/venv-bench/bin/python benchmarks/bench_ppo.py              # 3 seeds
    PYTHONPATH=. /work/venv-bench/bin/python benchmarks/bench_ppo.py --seeds 5 --steps 200000
    PYTHONPATH=. /work/venv-bench/bin/python benchmarks/bench_ppo.py --throughput

**Learning** (the default): for each seed, tinyrl's ``PPO`` with
:meth:`tinyrl.agents.PPOConfig.pendulum` and Stable-Baselines3's ``PPO("MlpPolicy")`` with
the same hyper-parameters, read from that preset: 4 copies of Pendulum-v1 in Gymnasium's
``SyncVectorEnv`` / SB3's ``DummyVecEnv``, the preset's steps per update, minibatch size,
epochs, gamma, lambda, clip range, entropy and value weights, gradient-norm clip,
learning rate decaying linearly to 0, the same 64-64 tanh networks for policy and value
(separate, orthogonally initialised, log sigma starting at 0, Adam with eps 1e-5), and the
preset's state-dependent exploration (gSDE, ``use_sde=True, sde_sample_freq=4``);
observations and rewards normalised by running statistics (SB3: ``VecNormalize`` with the
preset's gamma). Both train for ``--steps`` environment steps, one after the other in the
same process (one BLAS / torch thread each), and are then evaluated greedily on 20 episodes
of Pendulum-v1 seeded 1000 + seed. Printed: training wall-clock per seed and the ratio
SB3 / tinyrl, and both mean returns.

What differs, and cannot be made equal: SB3 updates its observation statistics at every step
(tinyrl after each rollout, so that a rollout is scored by the policy that collected it) and
samples in PyTorch; so the two runs of a seed are different runs of the same algorithm.

Measured (``--seeds 3 --steps 200000``, the preset with gSDE and gamma 0.98, one run on the
2-core machine while a Pong job held the other core): wall clock (CPU) per seed, tinyrl vs
SB3: seed 0 145.6 s (109.3 s) vs 372.4 s (361.1 s), seed 1 147.9 s (92.0 s) vs 446.1 s
(381.7 s), seed 2 123.0 s (111.4 s) vs 352.5 s (341.4 s): median **2.87x wall clock, 3.30x
CPU time** (SB3 / tinyrl). Greedy means over 20 episodes after 200,000 steps: tinyrl
-143.6 / -150.6 / -169.0 (3 of 3 at -200 or better), SB3 -457.1 / -148.8 / -162.7 (2 of 3).
The wall-clock ratio is below the CPU ratio because tinyrl's runs got a smaller share of
their core on the shared machine (CPU / wall 0.62-0.91, SB3's 0.86-0.97).

**Throughput** (``--throughput``): environment steps per second of collecting experience with
tinyrl's PPO (``act_batch`` on a batch of observations, then a vector step), on Pendulum-v1 in
Gymnasium's ``SyncVectorEnv`` (in this process) and ``AsyncVectorEnv`` (one process per
copy) with 1 and 2 copies, and on RaceTrack-v0 in tinyrl's vector env and in both of
Gymnasium's. On this 2-core machine shared with other jobs the absolute numbers are noisy;
each table comes from one run.
"""

from __future__ import annotations

import argparse
import os
import sys
import time

for _name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_name, "1")  # before NumPy and torch load

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from tinyrl.agents import PPOConfig, evaluate, make_vector_env
from tinyrl.agents.run_ppo import train_ppo

EVAL_EPISODES = 20


def run_tinyrl(seed, steps, config):
    cpu = time.process_time()
    run = train_ppo(
        "Pendulum-v1", steps=steps, seed=seed, num_envs=4, config=config, verbose=0,
        final_episodes=EVAL_EPISODES,
    )  # fmt: skip
    cpu = time.process_time() - cpu  # includes the final evaluation (a few percent)
    return run.train_time, cpu, run.evaluation.mean


def run_sb3(seed, steps, c: PPOConfig):
    import gymnasium
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import VecNormalize

    torch.set_num_threads(1)
    env = VecNormalize(
        make_vec_env("Pendulum-v1", n_envs=4, seed=seed),
        norm_obs=c.normalize_obs,
        norm_reward=c.normalize_rewards,
        gamma=c.gamma,
    )
    model = PPO(
        "MlpPolicy",
        env,
        n_steps=c.buffer_size // 4,
        batch_size=c.batch_size,
        n_epochs=c.epochs,
        gamma=c.gamma,
        gae_lambda=c.lam,
        clip_range=c.epsilon,
        ent_coef=c.beta,
        vf_coef=c.vf_coef,
        max_grad_norm=c.max_grad_norm,
        learning_rate=lambda remaining: c.lr * remaining,  # linear to 0, as tinyrl's
        use_sde=c.sde_sample_freq is not None,  # gSDE, features detached in both
        sde_sample_freq=c.sde_sample_freq or -1,
        policy_kwargs=dict(
            net_arch=dict(pi=list(c.hidden), vf=list(c.hidden)),
            activation_fn=torch.nn.Tanh,
            log_std_init=c.log_std_init,
        ),
        seed=seed,
        device="cpu",
        verbose=0,
    )
    start, cpu = time.perf_counter(), time.process_time()
    model.learn(steps)
    train_time, cpu = time.perf_counter() - start, time.process_time() - cpu
    env.training = False
    eval_env = gymnasium.make("Pendulum-v1")

    def policy(obs):
        action, _ = model.predict(env.normalize_obs(obs[None]), deterministic=True)
        return action[0]

    return train_time, cpu, evaluate(eval_env, policy, EVAL_EPISODES, seed=1000 + seed).mean


def learning(args):
    config = PPOConfig.pendulum()
    print(f"Pendulum-v1, {args.steps:,} steps per seed, 4 copies, PPOConfig.pendulum():")
    print(f"  {config}\n")
    print("seed   tinyrl s (cpu)   SB3 s (cpu)   ratio (cpu)   tinyrl return   SB3 return")
    ratios, cpu_ratios, ours, theirs = [], [], [], []
    for seed in range(args.first_seed, args.first_seed + args.seeds):
        t_ours, c_ours, r_ours = run_tinyrl(seed, args.steps, config)
        t_sb3, c_sb3, r_sb3 = run_sb3(seed, args.steps, config)
        ratios.append(t_sb3 / t_ours)
        cpu_ratios.append(c_sb3 / c_ours)
        ours.append(r_ours)
        theirs.append(r_sb3)
        print(
            f"{seed:4d} {t_ours:8.1f} ({c_ours:5.1f}) {t_sb3:7.1f} ({c_sb3:5.1f}) "
            f"{t_sb3 / t_ours:6.2f}x ({c_sb3 / c_ours:4.2f}x) {r_ours:12.1f} {r_sb3:12.1f}",
            flush=True,
        )
    print(
        f"\nmedian ratio {np.median(ratios):.2f}x wall clock, {np.median(cpu_ratios):.2f}x CPU "
        f"time (SB3 / tinyrl); mean return "
        f"tinyrl {np.mean(ours):.1f}, SB3 {np.mean(theirs):.1f}; seeds at -200 or better: "
        f"tinyrl {sum(r >= -200 for r in ours)}/{len(ours)}, "
        f"SB3 {sum(r >= -200 for r in theirs)}/{len(theirs)}"
    )


def collect_rate(envs, steps):
    """Environment steps per second of PPO acting on ``envs`` (no learning)."""
    from tinyrl.agents import PPO

    agent = PPO(envs.single_observation_space, envs.single_action_space, seed=0)
    obs, _ = envs.reset(seed=0)
    n = envs.num_envs
    start = time.perf_counter()
    for _ in range(steps // n):
        obs, *_ = envs.step(agent.act_batch(obs))
    rate = (steps // n) * n / (time.perf_counter() - start)
    envs.close()
    return rate


def throughput(args):
    print("environment steps per second while PPO acts (one run, noisy on a shared machine)")
    for env_id, steps in (("Pendulum-v1", 8000), ("RaceTrack-v0", 1000)):
        for backend in ("tinyrl", "sync", "async"):
            if backend == "tinyrl" and env_id == "Pendulum-v1":
                continue  # not a tinyrl env
            name = env_id if backend == "tinyrl" or env_id == "Pendulum-v1" else "tinyrl/" + env_id
            for n in (1, 2):
                rate = collect_rate(make_vector_env(name, n, backend=backend), steps)
                label = {"tinyrl": "tinyrl SyncVectorEnv", "sync": "gymnasium SyncVectorEnv",
                         "async": "gymnasium AsyncVectorEnv"}[backend]  # fmt: skip
                processes = n if backend == "async" else 1
                print(
                    f"{env_id:13s} {label:25s} copies {n}  processes {processes}: "
                    f"{rate:8.0f} steps/s",
                    flush=True,
                )


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--first-seed", type=int, default=0)
    parser.add_argument("--steps", type=int, default=100_000)
    parser.add_argument("--throughput", action="store_true", help="parallel actors only")
    args = parser.parse_args(argv)
    throughput(args) if args.throughput else learning(args)


if __name__ == "__main__":
    main()
