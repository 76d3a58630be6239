"""tinyrl's DQN against Stable-Baselines3's DQN on CartPole-v1: seeds solved, wall-clock time.

    python benchmarks/bench_dqn.py                   # 5 seeds, 50,000 steps each (~10 min)
    python benchmarks/bench_dqn.py --seeds 2         # a quicker look

Contenders, each trained on 50,000 steps of CartPole-v1 per seed:

* ``sb3-zoo``: Stable-Baselines3's ``DQN("MlpPolicy")`` with the rl-baselines3-zoo
  hyper-parameters for CartPole-v1 (``hyperparams/dqn.yml`` of DLR-RM/rl-baselines3-zoo,
  "Almost Tuned"): n_timesteps 5e4, learning_rate 2.3e-3, batch_size 64, buffer_size 100000,
  learning_starts 1000, gamma 0.99, target_update_interval 10, train_freq 256,
  gradient_steps 128, exploration_fraction 0.16, exploration_final_eps 0.04,
  net_arch [256, 256]; SB3's defaults for the rest (Huber loss, Adam, max_grad_norm 10,
  exploration from 1.0). It runs on tinyrl's CartPole through gymnasium (``tinyrl/CartPole-v1``).
* ``tinyrl-zoo``: tinyrl's DQN with exactly those hyper-parameters (same network, same
  number of gradient steps) and PyTorch's initialisation (``init="pytorch"``: W and b
  uniform on +-1/sqrt(n_in)): the like-for-like comparison. The start matters: with
  tinyrl's Glorot start instead, this setting held its policy to the end on 2 of seeds
  0-19, against 13 of 20 with PyTorch's start, the same as SB3's 13.
* ``tinyrl``: tinyrl's DQN with its own defaults (:class:`tinyrl.agents.DQNConfig`): the
  zoo's schedule with a 128-128 network, double DQN, squared error and learning rate 1e-3.

Protocol, the same for all: after the first episode that ends past each multiple of
``--check-every`` steps (1,000), a 10-episode greedy evaluation; if its mean reaches 475, a
100-episode evaluation confirms it. A seed is *solved* when a 100-episode mean reaches 475
within the budget; "time to solve" is the training wall-clock time up to that point.
Training always continues to the full budget, whose wall-clock time gives the speed ratio,
and ends with a final 100-episode evaluation (which also counts as a checkpoint; DQN's
return is not monotone, so it can be far below the best one). Evaluation time is not
counted as training time. All evaluations run on tinyrl's CartPole-v1 with seeds no
training episode uses.

Measured on an otherwise idle 2-core machine (one run, 5 seeds, 1 thread, the defaults of
this file): every contender solved 5/5; median time to solve sb3-zoo 39.9 s, tinyrl-zoo
14.3 s, tinyrl 7.2 s; full budget 66.1 / 21.2 / 9.8 s per seed (**3.12x** like for like,
**6.76x** with tinyrl's defaults). Held at the end (final 100-episode mean >= 475):
sb3-zoo 4/5 [500, 500, 500, 500, 111], tinyrl-zoo 4/5 [489, 500, 500, 249, 500], tinyrl 2/5
[119, 500, 500, 464, 129].

Five seeds cannot tell these apart, so each contender also ran 40 seeds, 0-19 and 200-219
(``--seeds 20`` and ``--first-seed 200 --seeds 20``, one contender per core with
``--only``): every contender solved all 40, and held at the end sb3-zoo 13 + 11 = 24/40,
tinyrl-zoo 13 + 12 = 25/40, tinyrl 14 + 15 = 29/40. The like-for-like pair agrees, as an
identical algorithm should; with Glorot's start instead of PyTorch's, tinyrl-zoo held only
2/20 on seeds 0-19.

How :class:`tinyrl.agents.DQNConfig`'s defaults were chosen (the tuning log)
-----------------------------------------------------------------------------
The defaults are rl-baselines3-zoo's CartPole-v1 setting (rounds of 128 gradient steps every
256 environment steps, against a target network refreshed just before each round, since
``target_update_interval`` < ``train_freq``) with four changes: a 128-128 network (half the
time per step of 256-256), double DQN, the lecture's squared-error loss instead of Huber, and
a learning rate of 1e-3 instead of 2.3e-3. The last two were chosen so that the policy
*holds* once CartPole is solved (DQN's return is not monotone). With this file's protocol
(50,000 steps, 100-episode greedy means), on the tuning seeds 100-119 every seed reached 475
and 19 of 20 were still at or above it at the end (Huber and 2.3e-3: 5 of 10 on seeds
100-109). On seeds 0-19 and 200-219, not used for tuning, 40 of 40 reached 475 and 29 of 40
held it; Stable-Baselines3's zoo DQN, on the same seeds, 40 of 40 and 24 of 40. The
lecture's one gradient step per environment step is ``DQNConfig.lecture()`` (``train_freq=1,
gradient_steps=1``, a hard target copy every ``target_update_interval=500`` steps, no double
DQN, rewards clipped to [-1, 1]); try it with ``--set train_freq=1 gradient_steps=1
target_update_interval=500 double=False max_grad_norm=None reward_clip=1``.

Timings are wall clock on whatever machine runs this, with ``--threads`` BLAS/torch threads
for both libraries (1 by default: these networks are too small to gain from more, and on a
busy machine extra threads only contend). On a shared machine the absolute numbers are noisy;
the ratio measured within one run is the figure to quote. The CPU time column is less
sensitive to other processes.
"""

from __future__ import annotations

import argparse
import ast
import os
import sys
import time

import tinyrl  # no NumPy: main() sets the BLAS threads before anything loads it

ZOO = dict(
    learning_rate=2.3e-3,
    batch_size=64,
    buffer_size=100_000,
    learning_starts=1000,
    gamma=0.99,
    target_update_interval=10,
    train_freq=256,
    gradient_steps=128,
    exploration_fraction=0.16,
    exploration_final_eps=0.04,
)
ZOO_NET = [256, 256]
SOLVED_AT = 475.0


def tinyrl_zoo_config(steps):
    """The zoo hyper-parameters in DQNConfig's names (epsilon decays over 16% of the budget)."""
    return dict(
        hidden=tuple(ZOO_NET),
        lr=ZOO["learning_rate"],
        batch_size=ZOO["batch_size"],
        buffer_size=ZOO["buffer_size"],
        learning_starts=ZOO["learning_starts"],
        gamma=ZOO["gamma"],
        target_update_interval=ZOO["target_update_interval"],
        train_freq=ZOO["train_freq"],
        gradient_steps=ZOO["gradient_steps"],
        exploration_steps=int(ZOO["exploration_fraction"] * steps),
        epsilon_end=ZOO["exploration_final_eps"],
        loss="huber",
        max_grad_norm=10.0,
        double=False,  # SB3's DQN is not double DQN
        init="pytorch",
    )  # SB3's nn.Linear layers start from PyTorch's default


class Checkpoints:
    """The evaluation protocol of the module docstring, shared by both libraries."""

    def __init__(self, policy, check_every, seed):
        from tinyrl.agents import evaluate
        from tinyrl.envs import make

        self.evaluate, self.env, self.policy = evaluate, make("CartPole-v1"), policy
        self.check_every, self.seed = check_every, seed
        self.next_check = check_every
        self.eval_time = self.eval_cpu = 0.0
        self.solved_step = self.solved_time = None
        self.start = time.perf_counter()

    def at_episode_end(self, total_steps):
        if self.solved_step is not None or total_steps < self.next_check:
            return
        self.next_check = (total_steps // self.check_every + 1) * self.check_every
        t0, c0 = time.perf_counter(), time.process_time()
        screen = self.evaluate(self.env, self.policy, n_episodes=10, seed=10_000 + self.seed)
        if screen.mean >= SOLVED_AT:
            full = self.evaluate(self.env, self.policy, n_episodes=100, seed=20_000 + self.seed)
            if full.mean >= SOLVED_AT:
                self.solved_step = total_steps
                self.solved_time = t0 - self.start - self.eval_time
        self.eval_time += time.perf_counter() - t0
        self.eval_cpu += time.process_time() - c0

    def finish(self, total_steps):
        """Training time of the whole budget, and the final 100-episode mean (a checkpoint too)."""
        train_time = time.perf_counter() - self.start - self.eval_time
        final = self.evaluate(self.env, self.policy, n_episodes=100, seed=30_000 + self.seed)
        if self.solved_step is None and final.mean >= SOLVED_AT:
            self.solved_step, self.solved_time = total_steps, train_time
        return train_time, final.mean


def run_tinyrl(seed, steps, check_every, config):
    from tinyrl.agents import DQN, train
    from tinyrl.envs import make

    env = make("CartPole-v1")
    agent = DQN(env.observation_space, env.action_space, seed=seed, **config)
    checks = Checkpoints(agent, check_every, seed)
    cpu = time.process_time()
    train(
        env,
        agent,
        total_steps=steps,
        seed=seed,
        verbose=0,
        callbacks=lambda event: checks.at_episode_end(event.total_steps),
    )
    cpu = time.process_time() - cpu - checks.eval_cpu
    train_time, final = checks.finish(steps)
    return dict(
        solved_step=checks.solved_step,
        solved_time=checks.solved_time,
        time=train_time,
        cpu=cpu,
        updates=agent.updates,
        final=final,
    )


def run_sb3(seed, steps, check_every):
    import gymnasium

    import tinyrl.gym  # registers tinyrl/CartPole-v1 with gymnasium

    gymnasium.register_envs(tinyrl.gym)
    from stable_baselines3 import DQN
    from stable_baselines3.common.callbacks import BaseCallback

    env = gymnasium.make("tinyrl/CartPole-v1")
    model = DQN(
        "MlpPolicy",
        env,
        seed=seed,
        device="cpu",
        verbose=0,
        policy_kwargs=dict(net_arch=ZOO_NET),
        **ZOO,
    )
    checks = Checkpoints(
        lambda obs: int(model.predict(obs, deterministic=True)[0]), check_every, seed
    )

    class AtEpisodeEnd(BaseCallback):
        def _on_step(self):
            if self.locals["dones"][0]:
                checks.at_episode_end(self.num_timesteps)
            return True

    cpu = time.process_time()
    model.learn(total_timesteps=steps, callback=AtEpisodeEnd())
    cpu = time.process_time() - cpu - checks.eval_cpu
    train_time, final = checks.finish(steps)
    return dict(
        solved_step=checks.solved_step,
        solved_time=checks.solved_time,
        time=train_time,
        cpu=cpu,
        updates=model._n_updates,
        final=final,
    )


def summarise(name, runs):
    solved = [r for r in runs if r["solved_step"] is not None]
    to_solve = (
        f"{sorted(r['solved_step'] for r in solved)[len(solved) // 2]:>7,} steps "
        f"{sorted(r['solved_time'] for r in solved)[len(solved) // 2]:6.1f} s"
        if solved
        else f"{'-':>21}"
    )
    total = sum(r["time"] for r in runs)
    held = sum(r["final"] >= SOLVED_AT for r in runs)
    print(
        f"{name:<11} {len(solved)}/{len(runs)} solved, {held}/{len(runs)} held at the end | "
        f"median to solve {to_solve} | "
        f"budget: {total / len(runs):6.1f} s/seed wall, "
        f"{sum(r['cpu'] for r in runs) / len(runs):6.1f}"
        f" s/seed cpu, {runs[0]['updates']:,} gradient steps | final 100-ep means "
        f"{[round(r['final']) for r in runs]}"
    )
    return total


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=5, help="number of seeds (5)")
    parser.add_argument(
        "--first-seed", type=int, default=0, help="seeds are first-seed, first-seed + 1, ... (0)"
    )
    parser.add_argument("--steps", type=int, default=50_000)
    parser.add_argument("--check-every", type=int, default=1_000)
    parser.add_argument("--threads", type=int, default=1, help="BLAS/torch threads (1)")
    parser.add_argument(
        "--set",
        nargs="+",
        default=[],
        metavar="FIELD=VALUE",
        help="override tinyrl's defaults, e.g. --set lr=5e-4 hidden=(64,64)",
    )
    parser.add_argument(
        "--only",
        nargs="+",
        choices=["sb3-zoo", "tinyrl-zoo", "tinyrl"],
        default=["sb3-zoo", "tinyrl-zoo", "tinyrl"],
    )
    args = parser.parse_args(argv)
    overrides = {k: ast.literal_eval(v) for k, v in (item.split("=", 1) for item in args.set)}
    if "numpy" in sys.modules:
        raise RuntimeError("run this file as a script: BLAS threads are set before numpy loads")
    for variable in tinyrl.BLAS_THREAD_VARIABLES:  # all three, to --threads (1 by default)
        os.environ[variable] = str(args.threads)
    import torch

    torch.set_num_threads(args.threads)
    contenders = {
        "sb3-zoo": lambda s: run_sb3(s, args.steps, args.check_every),
        "tinyrl-zoo": lambda s: run_tinyrl(
            s, args.steps, args.check_every, tinyrl_zoo_config(args.steps)
        ),
        "tinyrl": lambda s: run_tinyrl(s, args.steps, args.check_every, overrides),
    }
    results = {}
    for name in args.only:
        results[name] = []
        for seed in range(args.first_seed, args.first_seed + args.seeds):
            r = contenders[name](seed)
            solved = (
                f"solved at {r['solved_step']:,} steps ({r['solved_time']:.1f} s)"
                if r["solved_step"] is not None
                else "not solved"
            )
            print(
                f"  {name} seed {seed}: {solved}, budget {r['time']:.1f} s wall / "
                f"{r['cpu']:.1f} s cpu, final {r['final']:.1f}",
                flush=True,
            )
            results[name].append(r)
    print(
        f"\nCartPole-v1, {args.steps:,} steps, {args.seeds} seeds from {args.first_seed}, "
        f"{args.threads} thread(s), checks every {args.check_every:,} steps, "
        f"tinyrl overrides {overrides}; "
        f"solved = a 100-episode greedy mean >= {SOLVED_AT:g}"
    )
    totals = {name: summarise(name, runs) for name, runs in results.items()}
    for name in ("tinyrl-zoo", "tinyrl"):
        if "sb3-zoo" in totals and name in totals:
            print(
                f"wall-clock ratio sb3-zoo / {name} over the full budget: "
                f"{totals['sb3-zoo'] / totals[name]:.2f}x"
            )


if __name__ == "__main__":
    main()
