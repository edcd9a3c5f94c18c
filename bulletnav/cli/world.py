"""`bulletnav world check|random|show|metrics`."""
from __future__ import annotations

from bulletnav.cli.common import add_actions, add_json, add_seed, positive_int
from bulletnav.cli.world_check import check_command
from bulletnav.cli.world_make import random_command, show_command
from bulletnav.cli.world_metrics import metrics_command


def register(sub) -> None:
    wsub = add_actions(sub, "world", "world files: check, random, show, metrics", "check, random, show or metrics")

    check = wsub.add_parser("check", help="validate world files")
    check.add_argument("files", nargs="+", metavar="WORLD", help="world files (.toml) or shipped world names")
    add_json(check)
    check.set_defaults(func=_check)

    rnd = wsub.add_parser("random", help="write a random environment (paper section 4 rules)")
    add_seed(rnd)
    rnd.add_argument("--out", required=True, metavar="FILE", help="world file to write (.toml)")
    rnd.add_argument("--objects", type=positive_int, default=None, metavar="K",
                     help="number of objects placed before pruning")
    add_json(rnd)
    rnd.set_defaults(func=_random)

    show = wsub.add_parser("show", help="draw a world top-down (PNG, SVG or PDF)")
    show.add_argument("file", metavar="WORLD", help="world file (.toml) or a shipped world's name")
    show.add_argument("--out", required=True, metavar="FILE",
                      help="picture to write; its extension (.png, .svg, .pdf) is its format")
    add_json(show)
    show.set_defaults(func=_show)

    met = wsub.add_parser("metrics", help="BARN's difficulty metrics of every task, on the robot's C-space")
    met.add_argument("files", nargs="+", metavar="WORLD", help="world files (.toml) or shipped world names")
    met.add_argument("--robot", choices=("point", "tricycle"), default="tricycle",
                     help="whose C-space: the point robot (a point) or the tricycle (its footprint's "
                          "circumscribed circle, 0.351 m; default)")
    add_json(met)
    met.set_defaults(func=metrics_command)


def _check(args) -> int:
    return check_command(args)


def _random(args) -> int:
    return random_command(args)


def _show(args) -> int:
    return show_command(args)
