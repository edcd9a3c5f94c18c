"""Configuration-space occupancy grids and 8-connected grid shortest paths.

A robot is approximated by a disc: the C-space of a disc of radius r is the set
of centres whose clearance (core/geometry.py `clearance`, exact distance to
boxes, cylinders and mesh outlines, walls included) exceeds r. The grid covers
the arena [0, arena_x] x [0, arena_y] in square cells; cells outside it do not
exist (the arena edge bounds the map, as the edge of BARN's maps does).

The tricycle's disc is the circle circumscribed about its footprint, centred
on the footprint (hypot(length, width) / 2 = 0.351 m for the shipped URDF):
any path of that disc is collision-free for the footprint at every heading, so
a task found feasible here is not made infeasible by the footprint's corners
(the minimum turning radius is left to the OMPL oracle). The inscribed circle
(0.23 m) would be an optimistic bound only. The point robot's disc is 0.

grid_shortest_path is A* (octile heuristic, no corner cutting) followed by
string pulling along free lines of sight, so lengths are any-angle: a straight
line in an empty arena measures its true length, not its octile length.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from bulletnav.core.arrays import BoolArray, FloatArray, IntArray
from bulletnav.core.budgets import BUDGETS
from bulletnav.core.geometry import Shapes2D, clearance
from bulletnav.core.mapping.plan import astar
from bulletnav.core.robot.kinematics import TricycleParams
from bulletnav.core.world.model import World

CELL_SIZE = 0.04  # [m] default C-space cell: a 0.8 m gap leaves the tricycle's disc 0.1 m = 2-3 cells
CHUNK_PAIRS = 1_000_000  # (cell, shape part) pairs per clearance call: bounds its temporaries (~50 MB)
Cell = tuple[int, int]


def robot_radius(robot: str) -> float:
    """The C-space disc of a robot kind [m]: 0 for the point robot, the tricycle's
    footprint circumcircle (from its URDF) for the tricycle."""
    if robot == "point":
        return 0.0
    if robot == "tricycle":
        p = TricycleParams()
        return math.hypot(p.length, p.width) / 2
    raise ValueError(f"robot must be 'point' or 'tricycle': {robot!r}")


@dataclass(frozen=True)
class CSpace:
    """Free cells of a disc robot; cell (i, j) has its centre at ((i + 0.5) h, (j + 0.5) h)."""
    free: BoolArray  # (nx, ny) True where the disc fits
    cell: float  # [m] side of a cell
    radius: float  # [m] the robot's disc
    clearance: FloatArray  # (nx, ny) [m] distance from each cell centre to the nearest object or arena edge

    def __post_init__(self) -> None:
        if not (self.cell > 0 and self.radius >= 0) or self.free.shape != self.clearance.shape:
            raise ValueError(f"CSpace needs cell > 0, radius >= 0 and matching grids: {self.cell}, {self.radius}")

    def cell_of(self, xy: npt.ArrayLike) -> Cell:
        """The cell holding a point [m] (clamped into the grid)."""
        x, y = np.asarray(xy, float)[:2]
        nx, ny = self.free.shape
        return (min(max(int(x // self.cell), 0), nx - 1), min(max(int(y // self.cell), 0), ny - 1))

    def centres(self, cells: npt.ArrayLike) -> FloatArray:
        """Centres (N, 2) [m] of cells (N, 2)."""
        return (np.asarray(cells, float).reshape(-1, 2) + 0.5) * self.cell


def grid_shape(arena: tuple[float, float], cell: float) -> tuple[int, int]:
    """(nx, ny) cells of side `cell` [m] over an arena [m]."""
    return max(1, round(arena[0] / cell)), max(1, round(arena[1] / cell))


def shape_parts(world: World) -> int:
    """Boxes (walls too), cylinders and mesh outline edges: the parts each cell's clearance meets."""
    outline = sum(len(loop) for m in world.meshes for loop in m.outline)
    return max(1, len(world.all_boxes()) + len(world.cylinders) + outline)


def cspace_grid(world: World, radius: float, cell: float = CELL_SIZE) -> CSpace:
    """Rasterise a world's shapes into the C-space of a disc of `radius` [m]
    (the clearance a chunk of cells at a time: CHUNK_PAIRS bounds its memory;
    UserError over BUDGETS.metrics_cells, before any allocation)."""
    nx, ny = grid_shape(world.arena, cell)
    BUDGETS.metrics_cells.check(f"{world.source or world.name}: arena {world.arena[0]:g} x {world.arena[1]:g} m "
                                f"at {cell:g} m cells is", nx * ny, "use a coarser cell or a smaller arena")
    shapes = Shapes2D.from_world(world)
    chunk = max(1, CHUNK_PAIRS // shape_parts(world))
    near = np.empty(nx * ny)
    for k0 in range(0, nx * ny, chunk):
        k = np.arange(k0, min(nx * ny, k0 + chunk))
        pts = np.column_stack([(k // ny + 0.5) * cell, (k % ny + 0.5) * cell])
        edge = np.minimum.reduce([pts[:, 0], pts[:, 1], world.arena[0] - pts[:, 0], world.arena[1] - pts[:, 1]])
        near[k0:k0 + len(k)] = np.minimum(clearance(shapes, pts), edge)
    grid = near.reshape(nx, ny)
    return CSpace(free=grid > radius, cell=cell, radius=radius, clearance=grid)


@dataclass(frozen=True)
class GridPath:
    cells: IntArray  # (N, 2) the A* cells from start to goal, 8-connected
    corners: IntArray  # (K, 2) the cells kept by string pulling (first start, last goal)
    length: float  # [m] of the polyline through the corners' centres


def grid_shortest_path(free: BoolArray, start_cell: Cell, goal_cell: Cell, cell_size: float) -> GridPath | None:
    """Shortest 8-connected path over free cells (no corner cutting), shortened along
    free lines of sight; None if the goal cannot be reached (or an end is not free).
    The search is core/mapping/plan.astar on unit costs (blocked cells infinite)."""
    if not (free[start_cell] and free[goal_cell]):
        return None
    found = astar(np.where(free, 1.0, math.inf), start_cell, goal_cell, 1.0)
    if found is None:
        return None
    path = found.cells.astype(np.intp)
    corners = _string_pull(free, path)
    length = float(np.linalg.norm(np.diff(corners, axis=0), axis=1).sum()) * cell_size
    return GridPath(cells=path, corners=corners, length=length)


def line_of_sight(free: BoolArray, a: npt.ArrayLike, b: npt.ArrayLike) -> bool:
    """Is the segment between cell centres a and b free? (sampled every 1/4 cell, and
    the cells on both sides of each sample where it passes a cell corner)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    n = max(2, int(math.ceil(4 * float(np.abs(b - a).max()))) + 1)
    pts = a[None] + np.linspace(0.0, 1.0, n)[:, None] * (b - a)[None] + 0.5
    lo, hi = np.floor(pts - 1e-6).astype(np.intp), np.floor(pts + 1e-6).astype(np.intp)
    cells = np.concatenate([lo, hi, np.column_stack([lo[:, 0], hi[:, 1]]), np.column_stack([hi[:, 0], lo[:, 1]])])
    inside = (cells >= 0).all(axis=1) & (cells[:, 0] < free.shape[0]) & (cells[:, 1] < free.shape[1])
    return bool(inside.all() and free[cells[:, 0], cells[:, 1]].all())


def _string_pull(free: BoolArray, path: IntArray) -> IntArray:
    """Greedy shortcutting: from each kept cell, go on along the path while the
    straight line from it stays free; keep the last cell in sight."""
    keep, i, j = [0], 0, 2
    while j < len(path):
        if not line_of_sight(free, path[i], path[j]):
            i = j - 1
            keep.append(i)
        j += 1
    keep.append(len(path) - 1)
    corners: IntArray = path[sorted(set(keep))]
    return corners
