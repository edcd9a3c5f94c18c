"""The `bulletnav` console script: argparse subcommands, main(argv) -> exit code.

Each subcommand lives in its own module with `register(subparsers)`; modules
import their heavy layers (pybullet, torch, rerun) inside the handler, so
`bulletnav --help` and `world check` start fast.
"""
from __future__ import annotations

import importlib
import sys

from bulletnav.cli.common import ArgParser, run_handler

# Modules that provide subcommands; each has register(subparsers).
SUBCOMMAND_MODULES = (
    "world", "robot", "sonar", "data", "train", "episodes", "paper", "study", "flow",
)


def build_parser() -> ArgParser:
    parser = ArgParser(prog="bulletnav", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=ArgParser)
    sub.required = True
    for name in SUBCOMMAND_MODULES:
        try:
            module = importlib.import_module(f"bulletnav.cli.{name}")
        except ModuleNotFoundError as err:  # a subcommand not built yet
            if err.name != f"bulletnav.cli.{name}":
                raise
            continue
        module.register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(sys.argv[1:] if argv is None else argv)
    return run_handler(args)


if __name__ == "__main__":
    sys.exit(main())
