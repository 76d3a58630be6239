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
