"""The ``tinyrl`` command.

Each subcommand is one ``_add_<name>(subparsers)`` function that declares its arguments and
sets ``func`` to the function that runs it; the work itself lives in the library modules, so
this file only parses arguments. Run ``tinyrl --help`` for the list.
"""
from __future__ import annotations

import argparse
import sys

import tinyrl


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every subcommand registered."""
    parser = argparse.ArgumentParser(prog="tinyrl", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"tinyrl {tinyrl.__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    for add in _SUBCOMMANDS:
        add(subparsers)
    return parser


# Subcommands register here, in the order `tinyrl --help` lists them.
_SUBCOMMANDS: list = []


def _add_digits(subparsers) -> None:
    """``tinyrl digits``: train the lecture's sigmoid digit classifier, print test accuracy."""
    p = subparsers.add_parser("digits", help="train a 64-30-10 sigmoid MLP on the digits by SGD",
                              description="Train the lecture's sigmoid MLP (squared error, "
                              "SGD, lr 3.0, minibatches of 10) on the shipped 8x8 digits "
                              "and print its accuracy on the 397 test images.")
    p.add_argument("--epochs", type=_positive_int, default=30,
                   help="passes over the data (default 30)")
    p.add_argument("--seed", type=int, default=0, help="seed of split, weights, order (0)")
    p.add_argument("--hidden", type=_positive_int, default=30, help="hidden units (default 30)")
    p.set_defaults(func=_run_digits)


def _positive_int(text: str) -> int:
    """argparse type: an integer >= 1."""
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be a positive integer; got {value}")
    return value


def _run_digits(args) -> int:
    from tinyrl.nn.demo import train_digits

    result = train_digits(epochs=args.epochs, hidden=args.hidden, seed=args.seed)
    correct = round(result.test_accuracy * result.n_test)
    print(f"64-{args.hidden}-10 sigmoid MLP, {result.history.epochs} epochs of SGD on "
          f"{result.n_train} images: test accuracy {result.test_accuracy:.1%} "
          f"({correct}/{result.n_test})")
    return 0


_SUBCOMMANDS.append(_add_digits)


def _add_grade(subparsers) -> None:
    """``tinyrl grade PATH``: grade a notebook, a .py file or a folder of submissions."""
    p = subparsers.add_parser("grade", help="grade exercise submissions (isolated, with feedback)",
                              description="Run each submission's functions in a separate "
                              "process with time and memory limits, on inputs seeded per "
                              "student, and compare them with tinyrl's own implementation.")
    p.add_argument("path", help="a .ipynb or .py submission, or a folder of them")
    p.add_argument("--exercise", help="exercise id, e.g. 01 (default: from the notebook)")
    p.add_argument("--timeout", type=float, help="seconds per case (default: the exercise's)")
    p.add_argument("--gradescope", metavar="JSON", help="write Gradescope's results.json here "
                   "(for a folder: a directory of one JSON per submission)")
    p.add_argument("--csv", metavar="CSV", help="write a CSV summary, one row per submission")
    p.add_argument("--jobs", type=int, default=1, help="submissions graded at once (default 1)")
    p.add_argument("--student-id", help="seeds the inputs (default: the file name)")
    p.set_defaults(func=_run_grade)


def _run_grade(args) -> int:
    from tinyrl.grading.commands import grade_command

    if args.jobs < 1:
        raise SystemExit(f"tinyrl grade: --jobs must be >= 1; got {args.jobs}")
    return grade_command(args.path, exercise=args.exercise, timeout=args.timeout,
                         gradescope_path=args.gradescope, csv_path=args.csv, jobs=args.jobs,
                         student_id=args.student_id)


def _add_exercises(subparsers) -> None:
    """``tinyrl exercises build|check|export``: the student notebooks from the solutions."""
    p = subparsers.add_parser("exercises", help="generate exercises/ from solutions/",
                              description="build: write exercises/NN_*.ipynb from "
                              "solutions/ (solution regions become stubs); check: exit 1 if "
                              "exercises/ is not what build writes; export: the solutions "
                              "with nbgrader's or otter-grader's metadata.")
    p.add_argument("action", choices=["build", "check", "export"])
    p.add_argument("--solutions", default="solutions", help="folder (default solutions)")
    p.add_argument("--exercises", default="exercises", help="folder (default exercises)")
    p.add_argument("--tool", choices=["nbgrader", "otter"], help="for export")
    p.add_argument("--out", help="output folder, for export")
    p.set_defaults(func=_run_exercises)


def _run_exercises(args) -> int:
    from tinyrl.grading.commands import exercises_command

    if args.action == "export" and not (args.tool and args.out):
        raise SystemExit("tinyrl exercises export: needs --tool nbgrader|otter and --out DIR")
    return exercises_command(args.action, solutions=args.solutions, exercises=args.exercises,
                             tool=args.tool, out=args.out)


_SUBCOMMANDS += [_add_grade, _add_exercises]


def _add_train(subparsers) -> None:
    """``tinyrl train dqn CartPole-v1``: train an agent, save it and its learning curve."""
    p = subparsers.add_parser("train", help="train a DQN on an environment, save model and curve",
                              description="Train a DQN (tinyrl.agents.DQN, default "
                              "hyper-parameters) with a progress bar, stop once an evaluation "
                              "reaches the environment's reward threshold, evaluate 100 greedy "
                              "episodes, and write DIR/model.npz and DIR/learning_curve.png.")
    p.add_argument("algorithm", choices=["dqn"], help="the agent (dqn)")
    p.add_argument("env_id", metavar="ENV", help="a tinyrl env id, e.g. CartPole-v1")
    p.add_argument("--steps", type=int, default=50_000, help="environment steps (default 50000)")
    p.add_argument("--seed", type=int, default=0, help="seed of agent and env (default 0)")
    p.add_argument("--out", metavar="DIR", help="output folder (default runs/dqn-ENV-seedS)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=_run_train)


def _run_train(args) -> int:
    import os

    # BLAS is already single-threaded here: `import tinyrl` asks for it before numpy loads.
    import numpy as np

    from tinyrl.agents.run import train_dqn
    from tinyrl.plot.curves import plot_learning_curves

    if args.steps < 1:
        raise SystemExit(f"tinyrl train: --steps must be >= 1; got {args.steps}")
    out = args.out or os.path.join("runs", f"{args.algorithm}-{args.env_id}-seed{args.seed}")
    run = train_dqn(args.env_id, steps=args.steps, seed=args.seed, out=out,
                    verbose=0 if args.quiet else 1)
    ax = plot_learning_curves({"training episodes (epsilon-greedy)": run.history}, window=20,
                              title=f"DQN on {args.env_id}")
    h = run.history  # the periodic greedy evaluations, placed at the episode they followed
    ax.plot(np.searchsorted(np.cumsum(h.lengths), h.eval_steps) + 1, h.eval_returns, "o-",
            markersize=3, label="greedy evaluation (10 episodes)")
    ax.set_ylabel("return (training: moving average of 20 episodes)")
    ax.legend()
    curve = os.path.join(out, "learning_curve.png")
    ax.figure.savefig(curve, dpi=100, bbox_inches="tight")
    print(run.summary(args.env_id))
    print(f"saved {run.model_path} and {curve}")
    return 0


_SUBCOMMANDS.append(_add_train)


def main(argv: list[str] | None = None) -> int:
    """Entry point of the console script; returns the process exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if getattr(args, "func", None) is None:
        parser.print_help()
        return 2
    return int(args.func(args) or 0)


if __name__ == "__main__":
    sys.exit(main())
