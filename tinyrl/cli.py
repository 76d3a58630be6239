"""The ``tinyrl`` command.

Every subcommand is one row of :data:`SUBCOMMANDS`: its name, its help, a function that
declares its arguments and one that runs it. The work itself lives in the library modules
(the learning-curve figure in :mod:`tinyrl.plot.curves`), so this file only parses
arguments. Run ``tinyrl --help`` for the list.

NumPy is imported only inside the functions that run a subcommand, after :func:`main` has
asked for single-threaded BLAS (:func:`tinyrl.use_single_threaded_blas`): tinyrl's small
matrices run fastest on one thread, and BLAS reads its thread count once, when NumPy loads.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Callable
from dataclasses import dataclass

import tinyrl


def _positive_int(text: str) -> int:
    """argparse type: an integer >= 1."""
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be a positive integer; got {value}")
    return value


def _seed(text: str) -> int:
    """argparse type: a seed, an integer >= 0 (what NumPy's generators take)."""
    value = int(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be an integer >= 0; got {value}")
    return value


# -- tinyrl digits -------------------------------------------------------------------------
def _digits_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--epochs", type=_positive_int, default=30, help="passes over the data (default 30)"
    )
    p.add_argument("--seed", type=_seed, default=0, help="seed of split, weights, order (0)")
    p.add_argument("--hidden", type=_positive_int, default=30, help="hidden units (default 30)")


def _run_digits(args) -> int:
    from tinyrl.nn.demo import train_digits

    result = train_digits(epochs=args.epochs, hidden=args.hidden, seed=args.seed)
    correct = round(result.test_accuracy * result.n_test)
    print(
        f"64-{args.hidden}-10 sigmoid MLP, {result.history.epochs} epochs of SGD on "
        f"{result.n_train} images: test accuracy {result.test_accuracy:.1%} "
        f"({correct}/{result.n_test})"
    )
    return 0


# -- tinyrl grade --------------------------------------------------------------------------
def _grade_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("path", help="a .ipynb or .py submission, or a folder of them")
    p.add_argument("--exercise", help="exercise id, e.g. 01 (default: from the notebook)")
    p.add_argument("--timeout", type=float, help="seconds per case (default: the exercise's)")
    p.add_argument(
        "--gradescope",
        metavar="JSON",
        help="write Gradescope's results.json here "
        "(for a folder: a directory of one JSON per submission)",
    )
    p.add_argument("--csv", metavar="CSV", help="write a CSV summary, one row per submission")
    p.add_argument("--jobs", type=int, default=1, help="submissions graded at once (default 1)")
    p.add_argument("--student-id", help="seeds the inputs (default: the file name)")
    p.add_argument(
        "--secret", help="salts the inputs (or --secret-file, or $TINYRL_GRADING_SECRET)"
    )
    p.add_argument("--secret-file", help="a file whose first line is the secret")
    p.add_argument("--budget", type=float, default=120.0, help="seconds per submission (120)")
    p.add_argument("--require-sandbox", action="store_true", help="refuse to grade without bwrap")
    p.add_argument("--similarity", action="store_true", help="flag copied code (no score change)")


def _run_grade(args) -> int:
    from tinyrl.grading.commands import grade_command

    return grade_command(
        args.path,
        exercise=args.exercise,
        timeout=args.timeout,
        gradescope_path=args.gradescope,
        csv_path=args.csv,
        jobs=args.jobs,
        student_id=args.student_id,
        secret=args.secret,
        secret_file=args.secret_file,
        budget=args.budget,
        require_sandbox=args.require_sandbox,
        similarity=args.similarity,
    )


# -- tinyrl exercises ----------------------------------------------------------------------
def _exercises_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("action", choices=["build", "check", "export"])
    p.add_argument("--solutions", default="solutions", help="folder (default solutions)")
    p.add_argument("--exercises", default="exercises", help="folder (default exercises)")
    p.add_argument("--tool", choices=["nbgrader", "otter", "gradescope"], help="for export")
    p.add_argument("--out", help="output folder, for export")
    p.add_argument("--secret", help="gradescope export: the inputs' secret (default: random)")


def _run_exercises(args) -> int:
    from tinyrl.grading.commands import exercises_command

    if args.action == "export" and not (args.tool and args.out):
        raise SystemExit(
            "tinyrl exercises export: needs --tool nbgrader|otter|gradescope and --out DIR"
        )
    return exercises_command(
        args.action,
        solutions=args.solutions,
        exercises=args.exercises,
        tool=args.tool,
        out=args.out,
        secret=args.secret,
    )


# -- tinyrl train --------------------------------------------------------------------------
def _env_id(text: str, algorithm: str) -> str:
    """The id of an env whose spaces ``algorithm`` can learn on: for DQN a tinyrl id, for
    PPO also a gymnasium one (Pendulum-v1). Else an ``argparse.ArgumentTypeError``."""
    if algorithm == "reinforce":  # its job is the talk's: Pong from pixels
        if text != "Pong-v0":
            raise argparse.ArgumentTypeError(
                f"reinforce: expected Pong-v0 (the job trains REINFORCE from Pong's pixels), "
                f"got {text}"
            )
        return text
    if algorithm == "ppo":
        from tinyrl.agents.ppo_parts import check_spaces
        from tinyrl.agents.run_ppo import make_env as make
    else:
        from tinyrl.agents.dqn_inputs import check_spaces
        from tinyrl.envs import make
    try:
        env = make(text)
        check_spaces(env.observation_space, env.action_space)
    except (TypeError, ValueError) as error:
        raise argparse.ArgumentTypeError(str(error)) from error
    env.close()
    return text


class _EnvId(argparse.Action):
    """ENV, checked for the algorithm given before it (argparse has set it by then)."""

    def __call__(self, parser, namespace, values, option_string=None):
        try:
            setattr(namespace, self.dest, _env_id(values, namespace.algorithm))
        except argparse.ArgumentTypeError as error:
            parser.error(f"argument ENV: {error}")


def _train_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "algorithm", choices=["dqn", "reinforce", "ppo"], help="the agent (dqn, reinforce or ppo)"
    )
    p.add_argument(
        "env_id",
        metavar="ENV",
        action=_EnvId,
        help="a tinyrl env id, e.g. CartPole-v1 (ppo: also gymnasium's, e.g. Pendulum-v1)",
    )
    p.add_argument(
        "--steps",
        type=_positive_int,
        default=None,
        help="environment steps (default: dqn 50000 or the env's preset, Highway-v0 150000; "
        "reinforce 5000000; ppo the env's preset)",
    )
    p.add_argument("--seed", type=_seed, default=0, help="seed of agent and env (default 0)")
    p.add_argument("--out", metavar="DIR", help="output folder (default runs/ALGORITHM-ENV-seedS)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")


def _run_train(args) -> int:
    from tinyrl.agents.run import train_dqn
    from tinyrl.agents.run_ppo import train_ppo
    from tinyrl.plot.curves import save_learning_curve

    out = args.out or os.path.join("runs", f"{args.algorithm}-{args.env_id}-seed{args.seed}")
    if os.path.exists(out) and not os.path.isdir(out):
        print(f"tinyrl train: --out: expected a folder, got the file {out}", file=sys.stderr)
        return 2
    if args.algorithm == "reinforce":  # its own summary and points-per-game curve
        from tinyrl.agents.run_reinforce import run_command

        return run_command(args.env_id, steps=args.steps, seed=args.seed, out=out, quiet=args.quiet)
    job = {"dqn": train_dqn, "ppo": train_ppo}[args.algorithm]
    budget = {} if args.steps is None else {"steps": args.steps}
    run = job(args.env_id, **budget, seed=args.seed, out=out, verbose=0 if args.quiet else 1)
    print(run.summary(args.env_id))
    if run.history.episodes == 0:  # a curve needs at least one episode's return
        print(
            f"saved {run.model_path}; no learning curve: no episode finished in "
            f"{run.history.total_steps} steps"
        )
        return 0
    curve = save_learning_curve(
        run.history,
        os.path.join(out, "learning_curve.png"),
        title=f"{args.algorithm.upper()} on {args.env_id}",
    )
    print(f"saved {run.model_path} and {curve}")
    return 0


@dataclass(frozen=True)
class Subcommand:
    """One row of the table: ``tinyrl NAME ...``."""

    name: str
    help: str  # the line in ``tinyrl --help``
    description: str  # the paragraph in ``tinyrl NAME --help``
    arguments: Callable[[argparse.ArgumentParser], None]
    run: Callable[[argparse.Namespace], int]  # returns the exit code


# Every subcommand, in the order `tinyrl --help` lists them.
SUBCOMMANDS = (
    Subcommand(
        "digits",
        "train a 64-30-10 sigmoid MLP on the digits by SGD",
        "Train the lecture's sigmoid MLP (squared error, SGD, lr 3.0, minibatches of "
        "10) on the shipped 8x8 digits and print its accuracy on the 397 test images.",
        _digits_arguments,
        _run_digits,
    ),
    Subcommand(
        "grade",
        "grade exercise submissions (isolated, with feedback)",
        "Run each submission's functions in a separate process with time and memory "
        "limits, on inputs seeded per student, and compare them with tinyrl's own "
        "implementation.",
        _grade_arguments,
        _run_grade,
    ),
    Subcommand(
        "exercises",
        "generate exercises/ from solutions/",
        "build: write exercises/NN_*.ipynb from solutions/ (solution regions become "
        "stubs); check: exit 1 if exercises/ is not what build writes; export: the "
        "solutions with nbgrader's or otter-grader's metadata.",
        _exercises_arguments,
        _run_exercises,
    ),
    Subcommand(
        "train",
        "train a DQN, REINFORCE or PPO agent on an environment, save model and curve",
        "Train a DQN (tinyrl.agents.DQN, default hyper-parameters or the env's preset) "
        "with a progress bar, stop once an evaluation reaches the environment's reward threshold, "
        "evaluate 100 greedy episodes, and write DIR/model.npz and "
        "DIR/learning_curve.png. ppo: PPO (tinyrl.agents.PPO) from parallel copies with "
        "the env's preset (Pendulum-v1, RaceTrack-v0), 20 greedy episodes. reinforce: "
        "REINFORCE on Pong-v0 from 50 games at once, until it wins more points than it loses.",
        _train_arguments,
        _run_train,
    ),
)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every subcommand of :data:`SUBCOMMANDS`."""
    parser = argparse.ArgumentParser(
        prog="tinyrl",
        description="tinyrl: the course's command line (train agents, grade exercises).",
    )
    parser.add_argument("--version", action="version", version=f"tinyrl {tinyrl.__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    for command in SUBCOMMANDS:
        p = subparsers.add_parser(command.name, help=command.help, description=command.description)
        command.arguments(p)
        p.set_defaults(func=command.run)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of the console script; returns the process exit code."""
    if "numpy" not in sys.modules:  # the console script; a Python caller chose its threads
        tinyrl.use_single_threaded_blas()
    parser = build_parser()
    args = parser.parse_args(argv)
    if getattr(args, "func", None) is None:
        parser.print_help()
        return 2
    return int(args.func(args) or 0)


if __name__ == "__main__":
    sys.exit(main())
