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
import math
import os
import sys
from collections.abc import Callable
from dataclasses import dataclass

import tinyrl


def _integer(text: str, what: str) -> int:
    """``text`` as an integer: ``50000``, ``50_000`` or an integral ``5e4``; else an
    ``argparse.ArgumentTypeError`` saying ``what`` was expected."""
    try:
        return int(text)
    except ValueError:
        pass
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and value.is_integer() and abs(value) <= 2**53):
        raise argparse.ArgumentTypeError(f"must be {what}; got {text!r}")  # 2^53: exact
    return int(value)


def _positive_int(text: str) -> int:
    """argparse type: an integer >= 1."""
    value = _integer(text, "a positive integer")
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be a positive integer; got {value}")
    return value


def _seed(text: str) -> int:
    """argparse type: a seed, an integer >= 0 (what NumPy's generators take)."""
    value = _integer(text, "an integer >= 0")
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be an integer >= 0; got {value}")
    return value


MAX_HIDDEN = 10_000  # units; more is a typo, and 10^9 would ask NumPy for 477 GiB


def _hidden_units(text: str) -> int:
    """argparse type: a hidden-layer width in [1, MAX_HIDDEN]."""
    value = _positive_int(text)
    if value > MAX_HIDDEN:
        raise argparse.ArgumentTypeError(f"must be at most {MAX_HIDDEN:,}; got {value}")
    return value


def _usage_error(command: str, message: str) -> int:
    """Print the one line of a user error, as argparse's :meth:`_Parser.error` does; 2."""
    print(f"tinyrl {command}: error: {message}", file=sys.stderr)
    return 2


class _UserError(SystemExit):
    """A user error found after parsing, raised as argparse's are: exit code 2, and
    :func:`main` prints its one line (``str()``) on stderr."""

    def __init__(self, command: str, message: str):
        super().__init__(2)
        self.line = f"tinyrl {command}: error: {message}"

    def __str__(self):
        return self.line


# -- tinyrl digits -------------------------------------------------------------------------
def _digits_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--epochs", type=_positive_int, default=30, help="passes over the data (default 30)"
    )
    p.add_argument("--seed", type=_seed, default=0, help="seed of split, weights, order (0)")
    p.add_argument(
        "--hidden", type=_hidden_units, default=15, help="hidden units (default 15, the lecture's)"
    )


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
        raise _UserError("exercises", "export needs --tool nbgrader|otter|gradescope and --out DIR")
    if args.action != "export" and not os.path.isdir(args.solutions):  # e.g. not in the clone
        raise _UserError(
            "exercises", f"--solutions: expected a folder of NN_*.ipynb, got {args.solutions!r}"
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
class _EnvId(argparse.Action):
    """ENV, checked for the algorithm given before it (argparse has set it by then)."""

    def __call__(self, parser, namespace, values, option_string=None):
        from tinyrl.agents.train_envs import check_env_id

        try:
            setattr(namespace, self.dest, check_env_id(values, namespace.algorithm))
        except ValueError as error:
            parser.error(f"argument ENV: {error}")


def _train_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "algorithm",
        choices=["dqn", "reinforce", "ppo", "bc", "gail", "curriculum"],
        help="the agent (dqn, reinforce or ppo; bc, gail or curriculum on RaceTrack-v0)",
    )
    p.add_argument(
        "env_id",
        metavar="ENV",
        action=_EnvId,
        help="an env id, e.g. CartPole-v1 (the list per agent is below)",
    )
    p.add_argument(
        "--steps",
        type=_positive_int,
        default=None,
        help="environment steps (default: dqn 50000 or the env's preset, Highway-v0 200000; "
        "reinforce 8000000; ppo the env's preset)",
    )
    p.add_argument("--seed", type=_seed, default=0, help="seed of agent and env (default 0)")
    p.add_argument("--out", metavar="DIR", help="output folder (default runs/ALGORITHM-ENV-seedS)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.epilog_function = _train_epilog  # made when the help is shown: it makes every env


def _train_epilog() -> str:
    from tinyrl.agents.train_envs import help_text

    return help_text()


def _run_train(args) -> int:
    if args.out == "":
        return _usage_error("train", "--out: expected a folder, got ''")
    out = args.out or os.path.join("runs", f"{args.algorithm}-{args.env_id}-seed{args.seed}")
    if os.path.exists(out) and not os.path.isdir(out):
        return _usage_error("train", f"--out: expected a folder, got the file {out}")
    try:  # before training, not after it: an unwritable --out would waste the run
        os.makedirs(out, exist_ok=True)
    except OSError as error:
        return _usage_error("train", f"--out: cannot create the folder {out}: {error.strerror}")
    from tinyrl.agents.run import train_dqn
    from tinyrl.agents.run_ppo import train_ppo
    from tinyrl.plot.curves import save_learning_curve

    if args.algorithm == "reinforce":  # its own summary and points-per-game curve
        from tinyrl.agents.run_reinforce import run_command

        return run_command(args.env_id, steps=args.steps, seed=args.seed, out=out, quiet=args.quiet)
    if args.algorithm in ("bc", "gail", "curriculum"):  # record, train, race (issue 17)
        from tinyrl.agents.run_imitation import run_command

        return run_command(
            args.algorithm, args.env_id, steps=args.steps, seed=args.seed, out=out, quiet=args.quiet
        )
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


# -- tinyrl race (issue 17) ---------------------------------------------------------------
def _race_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--out",
        metavar="DIR",
        default=os.path.join("runs", "race"),
        help="output folder (default runs/race)",
    )
    p.add_argument("--seeds", help="car seeds, e.g. 100-104 or 100,101 (default 100-104)")
    p.add_argument("--steps", type=_positive_int, help="training steps per car (default 150000)")
    p.add_argument("--laps", type=_positive_int, help="laps per race (default 7)")
    p.add_argument("--workers", type=_positive_int, default=2, help="processes (default 2)")
    p.add_argument("--fast", action="store_true", help="a tiny run (also TINYRL_FAST=1)")
    p.add_argument("--load", metavar="DIR", help="remake table and figures from DIR/laps.csv")
    p.add_argument("--sample", action="store_true", help="cars drive sampled actions, not means")
    p.add_argument("--quiet", action="store_true", help="no progress lines")


def _run_race(args) -> int:
    from tinyrl.agents.run_race import run_command

    options = vars(args).copy()
    for name in ("command", "func"):
        options.pop(name, None)
    return run_command(**options)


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
        "train a 64-15-10 sigmoid MLP on the digits by SGD",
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
        "the env's preset (Pendulum-v1, RaceTrack-v0), 20 greedy episodes (Pendulum-v1: of "
        "the checkpoint best on validation starts). reinforce: "
        "REINFORCE on Pong-v0 from 50 games at once for the whole budget, the learning rate "
        "falling linearly from 3e-3 to 3e-4, then 10 evaluation games.",
        _train_arguments,
        _run_train,
    ),
    Subcommand(
        "race",
        "the racing thesis's RL / IL / CL comparison: table (CSV) and figures",
        "Train 5 cars each of PPO (RL), GAIL (IL) and PPO through the curriculum (CL) on "
        "RaceTrack-v0's seen tracks, race them and the scripted driver 7 laps of 3 seen and "
        "3 unseen tracks, and write DIR/table.csv, DIR/laps.csv and the figures "
        "(tinyrl.agents.race_study). About 21 min of CPU; --fast is a check that it runs.",
        _race_arguments,
        _run_race,
    ),
)


class _Formatter(argparse.HelpFormatter):
    """argparse's help layout, but each line of a description or epilog is its own
    paragraph (the env list of ``tinyrl train --help`` keeps one agent per line)."""

    def _fill_text(self, text, width, indent):
        lines = []
        for line in text.splitlines():
            margin = line[: len(line) - len(line.lstrip())]  # kept as the line's indent
            lines.append(super()._fill_text(line, width, indent + margin))
        return "\n".join(lines)


class _Parser(argparse.ArgumentParser):
    """A user error is one line on stderr and exit code 2 (argparse prints the usage too);
    ``epilog_function``, if set, makes the epilog when the help is shown."""

    epilog_function: Callable[[], str] | None = None

    def error(self, message):
        line = " ".join(str(message).split())
        self.exit(2, f"{self.prog}: error: {line} (see {self.prog} --help)\n")

    def format_help(self):
        if self.epilog_function is not None:
            self.epilog = self.epilog_function()
        return super().format_help()


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every subcommand of :data:`SUBCOMMANDS`."""
    parser = _Parser(
        prog="tinyrl",
        formatter_class=_Formatter,
        description="tinyrl: the course's command line (train agents, grade exercises).",
    )
    parser.add_argument("--version", action="version", version=f"tinyrl {tinyrl.__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    for command in SUBCOMMANDS:
        p = subparsers.add_parser(
            command.name,
            help=command.help,
            description=command.description,
            formatter_class=_Formatter,
        )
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
    try:
        return int(args.func(args) or 0)
    except _UserError as error:
        print(error, file=sys.stderr)
        raise
    except KeyboardInterrupt:  # Ctrl-C: one line, not Python's traceback
        print(f"tinyrl {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
