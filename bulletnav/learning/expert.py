"""The privileged expert of oracle-taught DAgger: a cost-to-go field per task.

The field is Dijkstra's distance to the goal over the 8-connected C-space grid
of the true map (core/world/cspace.py's clearance grid, cell 0.04 m), computed
once per task (scipy.sparse.csgraph). A cell is passable when its clearance
exceeds PASS_CLEARANCE (the footprint's half-width plus 2 cm: the robot's
centre line must fit); an edge costs its length times a weight that grows
linearly from 1 at SAFE_CLEARANCE to 1 + NEAR_WEIGHT at PASS_CLEARANCE, so
the descent keeps to the middle of gaps and away from walls.

Label at a TRUE pose: each of the net's 7 steering angles is held for
LOOKAHEAD metres (the tricycle's exact arc, core/robot/kinematics); the arc
whose footprint centre ends lowest on the field wins, among arcs whose
footprint (centre and front edge, sampled every control step) stays clear by
half the width. Holding a steering angle over the whole horizon respects the
minimum turning radius (0.4 m at 45 deg): a turn the tricycle cannot make
ends on a wall or high on the field. No clear arc: the one keeping the most
clearance. Ties (within TIE cells) go to the smallest steering angle.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from bulletnav.core.arrays import FloatArray
from bulletnav.core.geometry import Pose2
from bulletnav.core.interfaces import STEER_ANGLES
from bulletnav.core.representation import encode_steer
from bulletnav.core.robot.arcs import arc_points
from bulletnav.core.robot.kinematics import TricycleParams
from bulletnav.core.world.cspace import CSpace, cspace_grid
from bulletnav.core.world.model import World

LOOKAHEAD = 0.6  # [m] each arc is held this far: 10 control steps of 0.06 m
SAFE_CLEARANCE = 0.6  # [m] beyond this a cell costs its length
NEAR_WEIGHT = 4.0  # extra cost factor at PASS_CLEARANCE (linear in between)
TIE = 0.02  # [m] field differences below this are ties (smallest |steer| wins)


@dataclass(frozen=True)
class CostToGo:
    """Cost-to-go [m, weighted] of each grid cell to a task's goal (inf: unreachable)."""
    space: CSpace
    field: FloatArray  # (nx, ny)
    body: TricycleParams

    def __post_init__(self) -> None:
        if self.field.shape != self.space.free.shape:
            raise ValueError(f"CostToGo field {self.field.shape} != grid {self.space.free.shape}")

    def _cells(self, xy: FloatArray) -> tuple[np.ndarray, np.ndarray]:
        nx, ny = self.field.shape
        ij = np.floor_divide(xy, self.space.cell).astype(np.intp)  # as CSpace.cell_of
        return np.clip(ij[..., 0], 0, nx - 1), np.clip(ij[..., 1], 0, ny - 1)

    def value(self, xy: FloatArray) -> FloatArray:
        """Field at points (..., 2) [m] (nearest cell; outside the arena: inf)."""
        out: FloatArray = self.field[self._cells(xy)]
        inside = (xy[..., 0] >= 0) & (xy[..., 1] >= 0) & (xy[..., 0] < self.space.free.shape[0] * self.space.cell)
        inside &= xy[..., 1] < self.space.free.shape[1] * self.space.cell
        return np.where(inside, out, np.inf)

    def clearance_at(self, xy: FloatArray) -> FloatArray:
        out: FloatArray = self.space.clearance[self._cells(xy)]
        return out

    def steer_index(self, pose: Pose2, lookahead: float = LOOKAHEAD) -> int:
        """The expert's steering unit (index into STEER_ANGLES) at a true pose."""
        centre, front = arc_points(pose, self.body, lookahead)
        margin = np.minimum(self.clearance_at(centre), self.clearance_at(front)).min(axis=1)
        ok = margin > self.body.width / 2
        end = self.value(centre[:, -1])
        if not np.any(ok & np.isfinite(end)):
            return int(np.argmax(margin))
        cost = np.where(ok, end, np.inf)
        near = np.flatnonzero(cost <= cost.min() + TIE)
        return int(near[np.argmin(np.abs(STEER_ANGLES[near]))])


def passable_clearance(body: TricycleParams) -> float:
    return body.width / 2 + 0.02  # [m]


def cost_to_go(world: World, goal: tuple[float, float], body: TricycleParams | None = None) -> CostToGo:
    """The weighted Dijkstra field from `goal` over the world's clearance grid."""
    body = body or TricycleParams()
    space = cspace_grid(world, passable_clearance(body))
    nx, ny = space.free.shape
    free = space.free.copy()
    g = space.cell_of(goal)
    free[g] = True
    weight = 1.0 + NEAR_WEIGHT * np.clip((SAFE_CLEARANCE - space.clearance)
                                         / (SAFE_CLEARANCE - passable_clearance(body)), 0.0, 1.0)
    idx = np.arange(nx * ny).reshape(nx, ny)
    rows, cols, vals = [], [], []
    for di, dj in ((1, 0), (0, 1), (1, 1), (1, -1)):
        a, b = _shifted(nx, ny, di, dj)
        both = free[a] & free[b]
        if dj and di:  # no corner cutting: both cells beside the diagonal are free
            both &= free[b[0], a[1]] & free[a[0], b[1]]
        rows.append(idx[a][both])
        cols.append(idx[b][both])
        vals.append(math.hypot(di, dj) * space.cell * 0.5 * (weight[a][both] + weight[b][both]))
    n = nx * ny
    graph = coo_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n))
    dist = dijkstra(graph.tocsr(), directed=False, indices=int(idx[g]))
    return CostToGo(space=space, field=np.asarray(dist, float).reshape(nx, ny), body=body)


def _shifted(nx: int, ny: int, di: int, dj: int) -> tuple[tuple[slice, slice], tuple[slice, slice]]:
    """Slices a, b of an (nx, ny) grid such that b[k] is a[k]'s neighbour at (+di, +dj)."""
    ja = slice(max(0, -dj), ny - max(0, dj))
    jb = slice(max(0, dj), ny - max(0, -dj))
    return (slice(0, nx - di), ja), (slice(di, nx), jb)


def oracle_targets(field: CostToGo, true_poses: list[Pose2]) -> FloatArray:
    """(N, 7) steering targets (encode_steer of the expert's angle) at the true poses
    the robot had when it decided."""
    return np.array([encode_steer(float(STEER_ANGLES[field.steer_index(p)])) for p in true_poses], float)
