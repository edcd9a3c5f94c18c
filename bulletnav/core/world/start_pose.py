"""A task's start pose keeps the tricycle's whole footprint clear of every object.

The loader's point check keeps ROBOT_CLEARANCE (0.36 m, the footprint's
half-diagonal plus a margin) around the start's rear axle, but the tricycle's
footprint (TricycleParams length x width, 0.53 m x 0.46 m from its URDF) is
centred footprint_offset (0.2 m) ahead of the axle: a start 0.37 m from a box
and facing it passed the check, yet the body overlapped the box and the run
collided at step 1 (issue 25). footprint_problem(...) places that rectangle at
the start pose, grown on every side by the same margin (ROBOT_CLEARANCE minus
the half-diagonal, 9 mm), and names the first object it meets.
"""
from __future__ import annotations

import math
from collections.abc import Sequence

from bulletnav.core.arrays import FloatArray
from bulletnav.core.geometry import Pose2, Shapes2D, rect_collides, rect_corners
from bulletnav.core.robot.kinematics import TricycleParams
from bulletnav.core.world.model import ROBOT_CLEARANCE, Task, World


def footprint_margin(params: TricycleParams) -> float:
    """[m] the slack ROBOT_CLEARANCE leaves around the footprint's half-diagonal."""
    return max(0.0, ROBOT_CLEARANCE - math.hypot(params.length / 2, params.width / 2))


def footprint_problem(world: World, task: Task, labels: Sequence[str]) -> str | None:
    """Why the tricycle cannot stand at task.start in world (None: its footprint is clear).
    labels name the objects as Shapes2D.from_world(world) orders them (boxes, walls,
    cylinders, meshes)."""
    params = TricycleParams()
    margin = footprint_margin(params)
    pose = Pose2(*task.start)
    corners = rect_corners(pose, params.length + 2 * margin, params.width + 2 * margin,
                           params.footprint_offset)
    if not rect_collides(Shapes2D.from_world(world, walls=world.walls), corners):
        return None
    return (f"the tricycle's footprint ({params.length:g} m x {params.width:g} m, centred "
            f"{params.footprint_offset:g} m ahead of the start, plus {margin:.3f} m) at heading "
            f"{math.degrees(pose.theta):g} deg meets {_which(world, corners, labels)}")


def _which(world: World, corners: FloatArray, labels: Sequence[str]) -> str:
    """The label of the first object the rectangle meets, tried one object at a time."""
    alone = ([World("one", world.arena, boxes=(b,), walls=False) for b in world.boxes]
             + ([World("one", world.arena, walls=True)] * 4 if world.walls else [])
             + [World("one", world.arena, cylinders=(c,), walls=False) for c in world.cylinders]
             + [World("one", world.arena, meshes=(m,), walls=False) for m in world.meshes])
    for label, one in zip(labels, alone, strict=True):
        if rect_collides(Shapes2D.from_world(one, walls=one.walls), corners):
            return label if not label.startswith("the wall") else _wall(world, corners)
    return "an object"


def _wall(world: World, corners: FloatArray) -> str:
    """Which arena edge the rectangle crosses."""
    ax, ay = world.arena
    xs, ys = corners[:, 0], corners[:, 1]
    for crossed, label in ((ys.min() < 0, "the wall at y = 0"), (ys.max() > ay, f"the wall at y = {ay:g}"),
                           (xs.min() < 0, "the wall at x = 0"), (xs.max() > ax, f"the wall at x = {ax:g}")):
        if crossed:
            return label
    return "the arena wall"
