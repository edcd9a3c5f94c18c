"""The `bulletnav` console script: argparse subcommands, main(argv) -> exit code.

Each subcommand lives in its own module with `register(subparsers)`; modules
import their heavy layers (pybullet, torch, rerun) inside the handler, so
`bulletnav --help` and `world check` start fast.
"""
from __future__ import annotations

import argparse
import importlib
import sys

from bulletnav import __version__
from bulletnav.cli.common import ArgParser, run_handler

DESCRIPTION = """\
Sonar-based mobile robot navigation by a neural net (Pal & Kar 1996), in PyBullet:
make and check worlds, drive the robots, generate data and train the nets, run
episodes and campaigns, and regenerate the paper's tables, with recordings for
the rerun viewer."""

EPILOG = """\
examples:
  bulletnav run lab-1-scattered --task 0 --record run.rrd   # one episode of a shipped world; rerun run.rrd
  bulletnav lab --out out/lab                       # the laboratory experiment, 38 runs
  bulletnav paper --quick --plots figures/          # Tables 1-5 beside the paper's, as figures too
  bulletnav world random --seed 3 --out w.toml && bulletnav world show w.toml --out w.svg
  bulletnav eval --suite suite --navigator mypkg.planner:MyPlanner   # your own navigator (docs/spec.md 7)

Every command that produces a result takes --json (one JSON document on stdout).
Exit codes: 0 success, 1 the work ran and found a failure it reports, 2 bad input.
`bulletnav COMMAND --help` tells more about each command."""

# Modules that provide subcommands; each has register(subparsers).
SUBCOMMAND_MODULES = (
    "world", "robot", "sonar", "data", "train", "episodes", "paper", "study", "flow", "suite",
)


def build_parser() -> ArgParser:
    parser = ArgParser(prog="bulletnav", description=DESCRIPTION, epilog=EPILOG,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"bulletnav {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=ArgParser,
                                title="commands", help="what to do (each has its own --help)")
    sub.required = True
    for name in SUBCOMMAND_MODULES:
        importlib.import_module(f"bulletnav.cli.{name}").register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(sys.argv[1:] if argv is None else argv)
    return run_handler(args)


if __name__ == "__main__":
    sys.exit(main())
