"""BARN's difficulty metrics of a task, on the robot's C-space (Perille et al. 2020).

Perille, Truong, Xiao and Stone, "Benchmarking Metric Ground Navigation"
(SSRR 2020) rate a world by five metrics averaged over the cells of a
shortest path through the C-space occupancy grid. Here, with the C-space of
core/world/cspace.py (cells of h = 0.04 m; on an arena of more than
BUDGETS.metrics_cells such cells (or of more cell-shape pairs than
BUDGETS.metrics_pairs) the finest coarser h up to MAX_METRICS_CELL that
fits, and past that a one-line refusal) and the path sampled every h along
the string-pulled shortest path from start to goal:

- closest [m]: distance from each path point to the nearest C-space obstacle,
  i.e. the exact clearance (objects, walls and the arena edge) minus the disc radius;
- visibility [m]: mean over 8 rays (every 45 deg) of the free run from the point
  to the first occupied cell or the map edge;
- dispersion [-]: along 16 rays (every 22.5 deg, BARN's set) of DISPERSION_RADIUS,
  the number of changes between "meets an obstacle" and "does not" going once round
  (an even number, 0..16): how many openings the robot sees;
- characteristic [m]: over the 4 axes (0, 45, 90, 135 deg) the least free span
  through the point (both directions, the point's own cell included): a
  corridor's free width in C-space;
- tortuosity [-]: path length / straight start-goal distance (1 in an empty arena).

BARN's map edge and cells are its own (0.15 m); BARN reports metrics normalised
over its 300 worlds, here each maps onto [0, 1] by a fixed scale (SCALES) so that a
world's score does not depend on the others, and `difficulty` is their mean.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from bulletnav.core.arrays import BoolArray, FloatArray, IntArray
from bulletnav.core.budgets import BUDGETS
from bulletnav.core.world.cspace import (
    CELL_SIZE,
    CHUNK_PAIRS,
    CSpace,
    cspace_grid,
    grid_shape,
    grid_shortest_path,
    shape_parts,
)
from bulletnav.core.world.model import Task, World

# [m] the coarsest cell world metrics scales to on a large arena (a 0.8 m gap still leaves
# the tricycle's disc one cell); beyond it the arena is over BUDGETS.metrics_cells
MAX_METRICS_CELL = 0.1
DISPERSION_RADIUS = 1.0  # [m] reach of the dispersion rays (BARN: 3 cells)
# [0, 1] scores: closest, visibility, characteristic as 1 - value / scale;
# dispersion as value / scale; tortuosity as (value - 1) / scale; each clipped
SCALES = {"closest": 1.0, "visibility": 4.0, "dispersion": 8.0, "characteristic": 2.0, "tortuosity": 1.0}
METRIC_KEYS = ("closest", "visibility", "dispersion", "characteristic", "tortuosity", "shortest_path_m",
               "difficulty")


@dataclass(frozen=True)
class TaskMetrics:
    closest: float  # [m] mean distance to the nearest C-space obstacle along the path
    visibility: float  # [m] mean free run over 8 rays along the path
    dispersion: float  # [-] mean number of hit/miss changes over 16 rays
    characteristic: float  # [m] mean least free span over 4 axes
    tortuosity: float  # [-] path length / start-goal distance
    shortest_path_m: float  # [m] C-space shortest path, start to goal
    difficulty: float  # [-] mean of the five scores in [0, 1]

    def record(self) -> dict[str, float]:
        return {k: round(v, 4) for k, v in asdict(self).items()}


def difficulty_score(closest: float, visibility: float, dispersion: float, characteristic: float,
                     tortuosity: float) -> float:
    """The combined score in [0, 1]: the mean of the five metrics' scores (SCALES)."""
    parts = (1 - closest / SCALES["closest"], 1 - visibility / SCALES["visibility"],
             dispersion / SCALES["dispersion"], 1 - characteristic / SCALES["characteristic"],
             (tortuosity - 1) / SCALES["tortuosity"])
    return float(np.mean(np.clip(parts, 0.0, 1.0)))


def task_metrics(space: CSpace, task: Task) -> TaskMetrics | None:
    """BARN's metrics of one task; None when the C-space holds no path from start to goal."""
    start, goal = np.array(task.start[:2]), np.array(task.goal)
    path = grid_shortest_path(space.free, space.cell_of(start), space.cell_of(goal), space.cell)
    if path is None:
        return None
    poly = np.concatenate([start[None], space.centres(path.corners)[1:-1], goal[None]])
    length = float(np.linalg.norm(np.diff(poly, axis=0), axis=1).sum())
    cells = np.array([space.cell_of(p) for p in _sample(poly, space.cell)], np.intp)
    runs = _runs(space.free, cells, _directions(8))[0]  # (N, 8) [cells] free run each way
    values = dict(
        closest=float(np.maximum(space.clearance[cells[:, 0], cells[:, 1]] - space.radius, 0.0).mean()),
        visibility=float(runs.mean()) * space.cell,
        dispersion=float(_dispersion(space, cells).mean()),
        characteristic=float(_spans(runs).mean()) * space.cell,
        tortuosity=length / max(float(np.linalg.norm(goal - start)), 1e-9))
    return TaskMetrics(**values, shortest_path_m=length, difficulty=difficulty_score(**values))


def world_metrics(world: World, radius: float, cell: float | None = None) -> list[TaskMetrics | None]:
    """Metrics of every task of a world for a disc robot of `radius` [m]
    (default cell: metrics_cell of the world)."""
    space = cspace_grid(world, radius, metrics_cell(world) if cell is None else cell)
    return [task_metrics(space, t) for t in world.tasks]


def metrics_cell(world: World, source: str = "") -> float:
    """[m] CELL_SIZE, or for a large arena (or many shapes) the finest cell (in mm) whose grid
    fits BUDGETS.metrics_cells and BUDGETS.metrics_pairs; UserError (naming `source`) when
    even MAX_METRICS_CELL does not."""
    arena, parts = world.arena, shape_parts(world)
    limit = min(BUDGETS.metrics_cells.limit, BUDGETS.metrics_pairs.limit // parts)
    cell = max(CELL_SIZE, math.ceil(1e3 * math.sqrt(arena[0] * arena[1] / max(1, limit))) / 1e3)
    while math.prod(grid_shape(arena, cell)) > limit:
        cell += 0.001
    if cell > MAX_METRICS_CELL:
        cells = math.prod(grid_shape(arena, MAX_METRICS_CELL))
        what = f"{source + ': ' if source else ''}arena {arena[0]:g} x {arena[1]:g} m at {MAX_METRICS_CELL:g} m cells"
        BUDGETS.metrics_cells.check(f"{what} is", cells, "use a smaller arena")
        BUDGETS.metrics_pairs.check(f"{what} times its {parts:,} shape parts (boxes, walls, cylinders, "
                                    "mesh outline edges) is", cells * parts, "use a smaller arena or fewer objects")
    return round(cell, 3)


def _sample(poly: FloatArray, step: float) -> FloatArray:
    """Points every `step` [m] along a polyline, ends included."""
    out = [poly[:1]]
    for a, b in zip(poly[:-1], poly[1:], strict=True):
        n = max(1, math.ceil(float(np.linalg.norm(b - a)) / step))
        out.append(a[None] + np.linspace(0, 1, n + 1)[1:, None] * (b - a)[None])
    return np.concatenate(out)


def _directions(n: int) -> FloatArray:
    """n unit steps round the circle, scaled so that each lands on a cell lattice axis
    (every 45 deg: (1, 0), (1, 1), ...; 16: BARN's (1, 2) in-betweens too)."""
    if n == 8:
        return np.array([(1, 0), (1, 1), (0, 1), (-1, 1), (-1, 0), (-1, -1), (0, -1), (1, -1)], float)
    ang = np.arange(n) * 2 * math.pi / n
    return np.column_stack([np.cos(ang), np.sin(ang)])


def _runs(free: BoolArray, cells: IntArray, dirs: FloatArray, reach: int | None = None) -> tuple[FloatArray, BoolArray]:
    """(N, D) free run from each cell's centre along each direction to the first
    occupied or outside cell's edge, in cells (dirs' step length counted), and
    (N, D) whether an occupied cell (not the map's edge) ended it within reach.
    A chunk of cells at a time: CHUNK_PAIRS bounds the (cells, D, steps) samples."""
    steps = reach if reach is not None else sum(free.shape)
    chunk = max(1, CHUNK_PAIRS // (len(dirs) * steps))
    parts = [_runs_of(free, cells[k:k + chunk], dirs, steps) for k in range(0, len(cells), chunk)]
    if not parts:
        return np.zeros((0, len(dirs))), np.zeros((0, len(dirs)), bool)
    return np.concatenate([r for r, _ in parts]), np.concatenate([h for _, h in parts])


def _runs_of(free: BoolArray, cells: IntArray, dirs: FloatArray, steps: int) -> tuple[FloatArray, BoolArray]:
    nx, ny = free.shape
    k = np.arange(1, steps + 1)
    pts = cells[:, None, None, :] + 0.5 + k[None, None, :, None] * dirs[None, :, None, :]  # (N, D, K, 2)
    ij = np.floor(pts).astype(np.intp)
    inside = (ij[..., 0] >= 0) & (ij[..., 0] < nx) & (ij[..., 1] >= 0) & (ij[..., 1] < ny)
    ok = inside & free[np.clip(ij[..., 0], 0, nx - 1), np.clip(ij[..., 1], 0, ny - 1)]
    stop = (~ok).any(axis=2)
    first = np.where(stop, (~ok).argmax(axis=2), steps)  # index (from 0) of the first stop
    hit = stop & np.take_along_axis(inside, first.clip(0, steps - 1)[..., None], axis=2)[..., 0]
    runs: FloatArray = (first + 0.5) * np.linalg.norm(dirs, axis=1)[None]
    return runs, hit


def _spans(runs: FloatArray) -> FloatArray:
    """(N,) least free span over the 4 axes [cells], the cell itself included, from the
    (N, 8) free runs of _directions(8) (opposite directions are d and d + 4)."""
    spans: FloatArray = (runs[:, :4] + runs[:, 4:]).min(axis=1)
    return spans


def _dispersion(space: CSpace, cells: IntArray) -> IntArray:
    """(N,) changes between hit and miss going round 16 rays of DISPERSION_RADIUS."""
    reach = max(1, round(DISPERSION_RADIUS / space.cell))
    hit = _runs(space.free, cells, _directions(16), reach)[1]
    changes: IntArray = (hit != np.roll(hit, 1, axis=1)).sum(axis=1)
    return changes
