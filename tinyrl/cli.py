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
    p.add_argument("--epochs", type=int, default=30, help="passes over the data (default 30)")
    p.add_argument("--seed", type=int, default=0, help="seed of split, weights, order (0)")
    p.add_argument("--hidden", type=int, default=30, help="hidden units (default 30)")
    p.set_defaults(func=_run_digits)


def _run_digits(args) -> int:
    from tinyrl.nn.demo import train_digits

    result = train_digits(epochs=args.epochs, hidden=args.hidden, seed=args.seed)
    correct = round(result.test_accuracy * result.n_test)
    print(f"64-{args.hidden}-10 sigmoid MLP, {result.history.epochs} epochs of SGD on "
          f"{result.n_train} images: test accuracy {result.test_accuracy:.1%} "
          f"({correct}/{result.n_test})")
    return 0


_SUBCOMMANDS.append(_add_digits)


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
