"""Lines of motion (the paper's Fig. 6): a navigator's direction on a grid, and its traps.

For a world and a goal, the point robot is placed at the centre of every
grid cell (spacing [m]) that it can stand in (the point, or its disc of
point_radius, clear of every object by half a spacing), heading as if it came from the start S, and
hears the ideal sonar (the exact sector minima of the paper's training
data). The flow at the cell is the world direction the navigator chooses
there with an empty memory, as at the start of a trajectory (context units
c_0 = 0; VFH first hears WARMUP scans so that its certainty grid exists).

Facing cells ("lines of motion facing one another", Fig. 6): two
neighbouring cells p, q (4-neighbourhood) whose flows u, v differ by more
than TRAP_ANGLE (135 deg) and head for each other: u . (q - p) > 0 and
v . (p - q) > 0 (flows that split apart or shear past each other are not
traps: behind an object the flow splits by design, Fig. 2).
Cells within GOAL_EXCLUSION of the goal are left out (every flow converges
on the goal itself by design).

Traps, and what the context of a context net is: a facing pair traps a
robot only if, stepping from p towards q, the robot then turns back at q
and, stepping from q, turns back at p: the oscillation of section 4. So
each facing pair is replayed as two short episodes, "decide at p, then at
q" and "decide at q, then at p", with the navigator's memory carried from
the first decision to the second exactly as in a run (for the context net:
the context units of equation 4 built from its decision at the first cell).
The pair is a trap when both second decisions turn back by more than
TRAP_ANGLE. A memoryless navigator (the reactive net, the potential field)
decides at q as it would afresh, so for it every facing pair is a trap;
memory can resolve a facing pair by keeping the robot on its way. Trap
cells are the cells of trap pairs; connected trap cells (8-connectivity)
form trap regions.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from bulletnav.core.geometry import Pose2, clearance, wrap_angle
from bulletnav.core.interfaces import Observation
from bulletnav.core.params import POINT_RADIUS
from bulletnav.core.world.model import Task, World
from bulletnav.navigators.base import as_command
from bulletnav.navigators.registry import build_navigator, is_builtin, navigator_names
from bulletnav.runner.options import EpisodeOptions
from bulletnav.runner.rig import Rig, RigConfig, build_rig

TRAP_ANGLE = math.radians(135.0)  # [rad] neighbours this far apart in direction oppose
NEIGHBOURS = ((0, 1), (1, 0))  # right and upper neighbour: each 4-neighbour pair once
WARMUP = {"vfh": 5}  # scans a navigator hears at a cell before its flow is read
FLOW_NAVIGATORS = navigator_names("point", first="reactive", privileged=False)


@dataclass
class Flow:
    xs: np.ndarray  # (nx,) [m] cell centres
    ys: np.ndarray  # (ny,) [m]
    direction: np.ndarray  # (ny, nx) [rad] world direction of motion, nan where no robot fits
    trap: np.ndarray  # (ny, nx) bool
    regions: int  # connected trap regions
    goal: tuple[float, float]
    start: tuple[float, float]
    facing: np.ndarray  # (ny, nx) bool: in a pair whose fresh flows face each other

    def summary(self) -> dict:
        return {"cells": int(np.isfinite(self.direction).sum()), "trap_cells": int(self.trap.sum()),
                "facing_cells": int(self.facing.sum()),
                "trap_regions": int(self.regions), "grid": [len(self.xs), len(self.ys)],
                "trap_angle_deg": math.degrees(TRAP_ANGLE)}


def make_navigator(name: str, model: str | None = None):
    """The point-robot navigator for the flow, with the step it was made for (its own)."""
    if name not in FLOW_NAVIGATORS and is_builtin(name):  # one from outside: EpisodeOptions checks it
        raise ValueError(f"--navigator {name}: must be one of {', '.join(FLOW_NAVIGATORS)}")
    return build_navigator(EpisodeOptions(navigator=name, robot="point", model=model or ""))


def point_rig(world: World, point_radius: float = POINT_RADIUS) -> Rig:
    """The point robot with the ideal sonar (exact sector minima), its ring on the goal direction.
    The ideal sonar draws no random numbers."""
    return build_rig(world, RigConfig(aim="goal", point_radius=point_radius), np.random.default_rng(0))


def observe_at(rig: Rig, xy, heading: float, goal) -> Observation:
    """What the point robot standing at xy with this heading [rad] sees."""
    rig.reset(Pose2(xy[0], xy[1], heading))
    return rig.observe(goal)[1]


def _decide(nav, rig: Rig, cell, heading: float, goal) -> float:
    return float(as_command(nav.decide(observe_at(rig, cell, heading, goal)), "point", 0.0)[0])  # the direction


def fresh_direction(nav, rig: Rig, cell, start, goal) -> float:
    """World direction chosen at `cell` by a navigator that starts there (empty memory;
    VFH first hears WARMUP[vfh] scans so that its certainty grid exists)."""
    line = np.asarray(cell, float) - np.asarray(start, float)
    heading = math.atan2(line[1], line[0]) if np.hypot(*line) > 1e-9 else 0.0
    nav.reset(Task((float(start[0]), float(start[1]), heading), tuple(goal)))
    for _ in range(WARMUP.get(getattr(nav, "name", ""), 0)):
        _decide(nav, rig, cell, heading, goal)
    return _decide(nav, rig, cell, heading, goal)


def facing_pairs(direction: np.ndarray):
    """Neighbouring cells whose flows differ by > TRAP_ANGLE and close in on each other:
    yields ((j, i), (j2, i2)) index pairs."""
    ny, nx = direction.shape
    padded = np.pad(direction, 1, constant_values=np.nan)
    for dj, di in NEIGHBOURS:  # dj along y (rows), di along x (columns)
        b = padded[1 + dj:1 + dj + ny, 1 + di:1 + di + nx]  # the neighbour of each cell
        ok = np.isfinite(direction) & np.isfinite(b)
        a, b = np.where(ok, direction, 0.0), np.where(ok, b, 0.0)
        e = np.array([di, dj], float) / math.hypot(di, dj)
        apart = np.abs(wrap_angle(a - b)) > TRAP_ANGLE
        towards = np.cos(a) * e[0] + np.sin(a) * e[1] > 0  # p's flow heads for q
        back = np.cos(b) * e[0] + np.sin(b) * e[1] < 0  # and q's for p
        closing = towards & back
        for j, i in zip(*np.nonzero(ok & apart & closing), strict=False):
            yield (int(j), int(i)), (int(j + dj), int(i + di))


def reverses(nav, rig: Rig, first, second, start, goal) -> bool:
    """Does a robot that decided at `first` and stepped to `second` (memory carried, as in an
    episode) turn back there by more than TRAP_ANGLE?"""
    u = fresh_direction(nav, rig, first, start, goal)
    w = _decide(nav, rig, second, u, goal)
    return abs(float(wrap_angle(w - u))) > TRAP_ANGLE


def count_regions(mask: np.ndarray) -> int:
    """Connected components (8-connectivity) of a bool grid."""
    seen = np.zeros_like(mask, bool)
    regions = 0
    for j, i in zip(*np.nonzero(mask), strict=False):
        if seen[j, i]:
            continue
        regions += 1
        stack = [(j, i)]
        seen[j, i] = True
        while stack:
            y, x = stack.pop()
            for dy in (-1, 0, 1):
                for dx in (-1, 0, 1):
                    v, u = y + dy, x + dx
                    if 0 <= v < mask.shape[0] and 0 <= u < mask.shape[1] and mask[v, u] and not seen[v, u]:
                        seen[v, u] = True
                        stack.append((v, u))
    return regions


def compute_flow(world: World, goal, navigator: str = "reactive", spacing: float = 0.2,
                 start=None, model: str | None = None, point_radius: float = POINT_RADIUS) -> Flow:
    """The flow of `navigator` (FLOW_NAVIGATORS) over `world` towards `goal` (module docstring).
    start: where the robot comes from (sets the heading at each cell; default task 0's start);
    point_radius [m]: the point robot's size (0: a point)."""
    if not (math.isfinite(spacing) and spacing > 0):
        raise ValueError(f"need spacing > 0: {spacing}")
    start = tuple(start) if start is not None else tuple(world.tasks[0].start[:2])
    nav = make_navigator(navigator, model)
    rig = point_rig(world, point_radius)
    xs = np.arange(spacing / 2, world.arena[0], spacing)
    ys = np.arange(spacing / 2, world.arena[1], spacing)
    gx, gy = np.meshgrid(xs, ys)
    cells = np.column_stack([gx.ravel(), gy.ravel()])
    free = clearance(rig.shapes, cells) > rig.radius + spacing / 2
    direction = np.full(len(cells), np.nan)
    for k in np.nonzero(free)[0]:
        direction[k] = fresh_direction(nav, rig, cells[k], start, goal)
    direction = direction.reshape(gx.shape)
    near_goal = (np.hypot(gx - goal[0], gy - goal[1]) < goal_exclusion(spacing))
    facing = np.zeros(gx.shape, bool)
    trap = np.zeros(gx.shape, bool)
    for p, q in facing_pairs(direction):
        if near_goal[p] or near_goal[q]:
            continue
        facing[p] = facing[q] = True
        cp, cq = (gx[p], gy[p]), (gx[q], gy[q])
        if reverses(nav, rig, cp, cq, start, goal) and reverses(nav, rig, cq, cp, start, goal):
            trap[p] = trap[q] = True
    return Flow(xs, ys, direction, trap, count_regions(trap), tuple(goal), start, facing)


def goal_exclusion(spacing: float) -> float:
    """[m] radius round the goal left out of the trap count."""
    return max(0.3, 1.5 * spacing)
