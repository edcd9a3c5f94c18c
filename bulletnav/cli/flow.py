"""`bulletnav flow WORLD --goal X Y --out flow.png|.svg|.pdf`: lines of motion (the paper's Fig. 6).

The point robot's direction of motion under a navigator on a grid over the
world (ideal sonar), drawn as a quiver over the world, trap cells marked
(definitions: bulletnav/studies/flow.py). Exit 0 when the picture is
written (traps are a finding of the picture, not a fault); 2 on bad input.
JSON: {"world", "navigator", "goal", "start", "spacing", "point_radius", "cells",
"facing_cells", "trap_cells", "trap_regions", "grid", "trap_angle_deg", "out"}.
"""
from __future__ import annotations

import math
import sys

import numpy as np

from bulletnav.cli.common import (
    EXIT_OK,
    add_json,
    add_point_radius,
    atomic_write_bytes,
    emit_json,
    finite_float,
    plot_path,
    positive_float,
)
from bulletnav.cli.episodes import add_navigator, check_model, check_model_option, check_navigator, load_worlds
from bulletnav.core.budgets import BUDGETS
from bulletnav.core.geometry import Shapes2D, clearance
from bulletnav.errors import UserError
from bulletnav.navigators.registry import navigator_names
from bulletnav.runner.options import EpisodeOptions
from bulletnav.studies.flow import compute_flow

NAVIGATORS = navigator_names("point", first="reactive", privileged=False)  # the flow is the point robot's


def register(sub) -> None:
    p = sub.add_parser("flow", help="lines of motion of a navigator over a world (paper Fig. 6)")
    p.add_argument("world", metavar="WORLD", help="world file or shipped world name")
    p.add_argument("--goal", nargs=2, type=finite_float, metavar=("X", "Y"), required=True,
                   help="goal position [m]")
    p.add_argument("--start", nargs=2, type=finite_float, metavar=("X", "Y"), default=None,
                   help="where the robot comes from (heading at each cell); default task 0's start")
    add_navigator(p, NAVIGATORS, "reactive")
    p.add_argument("--robot", choices=("point",), default="point",
                   help="the flow is drawn for the omnidirectional point robot (default point)")
    p.add_argument("--model", metavar="FILE", default="", help="weights for a net navigator")
    p.add_argument("--spacing", type=positive_float, default=0.2, metavar="M",
                   help="grid spacing [m] (default 0.2)")
    p.add_argument("--out", metavar="FILE", required=True,
                   help="picture to write; its extension (.png, .svg, .pdf) is its format")
    add_point_radius(p)
    add_json(p)
    p.set_defaults(func=_flow)


def flow_spacing(arena: tuple[float, float]) -> float:
    """[m] the finest spacing (in cm) whose grid fits BUDGETS.flow_cells."""
    spacing = math.ceil(100 * math.sqrt(arena[0] * arena[1] / BUDGETS.flow_cells.limit)) / 100
    while math.ceil(arena[0] / spacing) * math.ceil(arena[1] / spacing) > BUDGETS.flow_cells.limit:
        spacing += 0.01
    return round(spacing, 2)


def _inside(world, xy, option: str, radius: float) -> None:

    if not (0 <= xy[0] <= world.arena[0] and 0 <= xy[1] <= world.arena[1]):
        raise UserError(f"{option} {xy[0]:g} {xy[1]:g}: outside the arena of {world.name} "
                        f"(0..{world.arena[0]:g} x 0..{world.arena[1]:g} m)")
    if clearance(Shapes2D.from_world(world), np.asarray([xy], float))[0] <= radius:
        raise UserError(f"{option} {xy[0]:g} {xy[1]:g}: inside or touching an object")


def _flow(args) -> int:
    world = load_worlds([args.world])[0]
    _inside(world, args.goal, "--goal", args.point_radius)
    if args.start is not None:
        _inside(world, args.start, "--start", args.point_radius)
    check_navigator(args.navigator, "point", NAVIGATORS)
    check_model_option(args.model, args.navigator)
    check_model(EpisodeOptions(navigator=args.navigator, robot="point", model=args.model))
    out, fmt = plot_path(args.out, "--out")
    if args.spacing > min(world.arena) / 2:
        raise UserError(f"--spacing {args.spacing:g}: wider than half the arena")
    cells = math.ceil(world.arena[0] / args.spacing) * math.ceil(world.arena[1] / args.spacing)
    BUDGETS.flow_cells.check(f"--spacing {args.spacing:g}: arena {world.arena[0]:g} x {world.arena[1]:g} m "
                             f"at {args.spacing:g} m cells is", cells,
                             f"use a wider --spacing (at least {flow_spacing(world.arena):g} m here)")
    from bulletnav.plots.flow import render_flow
    flow = compute_flow(world, tuple(args.goal), args.navigator, spacing=args.spacing,
                        start=args.start, model=args.model or None, point_radius=args.point_radius)
    atomic_write_bytes(out, render_flow(world, flow, args.navigator, fmt=fmt))
    doc = {"world": world.name, "navigator": args.navigator, "goal": list(args.goal),
           "start": list(flow.start), "spacing": args.spacing, "point_radius": args.point_radius,
           "out": str(out), **flow.summary()}
    if args.json:
        emit_json(doc)
    else:
        print(f"{out}: {doc['trap_cells']} trap cells in {doc['trap_regions']} regions, "
              f"{doc['facing_cells']} facing cells, of {doc['cells']} cells", file=sys.stdout)
    return EXIT_OK
