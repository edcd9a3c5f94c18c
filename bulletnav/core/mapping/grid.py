"""A log-odds occupancy grid (Moravec and Elfes 1985; Thrun, Burgard and Fox ch. 9).

Each cell holds l = log(p / (1 - p)) of being occupied, 0 = unknown (p = 0.5).
Evidence adds: a reading's inverse model (core/mapping/inverse.py) says how
much, and the sum is clamped so that a cell seen many times can still change
its mind (a smeared or ghost echo is not believed for ever). The grid lives in
the frame the robot believes (odometry in the lab setting): with drift, what
it maps drifts with it.

The grid is axis-aligned: cell (i, j) covers x in [x0 + i c, x0 + (i+1) c),
y in [y0 + j c, y0 + (j+1) c), c = cell size, (x0, y0) = origin.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from bulletnav.core.arrays import FloatArray, IntArray
from bulletnav.core.budgets import BUDGETS


@dataclass(frozen=True)
class GridConfig:
    """Resolution, size and evidence weights of a log-odds occupancy grid.

    The evidence values are the log-odds one reading adds (l_occupied > 0 for
    the arc at the range, l_free < 0 for the wedge short of it, l_no_echo
    the weaker free evidence of a sector that heard nothing; inverse.py).
    """
    cell: float = 0.1  # [m] cell size
    margin: float = 3.0  # [m] the grid spans the start-goal box plus this on every side
    l_occupied: float = 0.85  # [-] log-odds added at an echo's range (p = 0.70)
    l_free: float = -0.4  # [-] log-odds added short of an echo (p = 0.40)
    l_no_echo: float = -0.1  # [-] log-odds added where a sector heard nothing (p = 0.475)
    l_min: float = -2.0  # [-] clamp below (p = 0.12)
    l_max: float = 3.5  # [-] clamp above (p = 0.97)
    occupied: float = 0.62  # [-] log-odds above which a cell counts as an obstacle (p = 0.65)

    def __post_init__(self) -> None:
        if not (math.isfinite(self.cell) and self.cell > 0 and math.isfinite(self.margin) and self.margin >= 0):
            raise ValueError(f"GridConfig needs cell > 0 and margin >= 0 [m]: {self.cell}, {self.margin}")
        if not (self.l_occupied > 0 and self.l_free < 0 and self.l_free <= self.l_no_echo <= 0):
            raise ValueError("GridConfig needs l_occupied > 0 and l_free <= l_no_echo <= 0, got "
                             f"{self.l_occupied}, {self.l_free}, {self.l_no_echo}")
        if not (self.l_min < 0 < self.l_max and self.l_min < self.occupied < self.l_max):
            raise ValueError(f"GridConfig needs l_min < 0 < l_max and l_min < occupied < l_max: "
                             f"{self.l_min}, {self.l_max}, {self.occupied}")


def covering_box(config: GridConfig, a: tuple[float, float], b: tuple[float, float],
                 ) -> tuple[FloatArray, tuple[int, int]]:
    """(corner [m], shape) of the grid over the box of a and b [m] widened by config.margin."""
    lo = np.minimum(a, b) - config.margin
    shape = np.ceil((np.maximum(a, b) + config.margin - lo) / config.cell).astype(int)
    return lo, (int(shape[0]), int(shape[1]))


def check_map_budget(config: GridConfig, a: tuple[float, float], b: tuple[float, float], what: str = "") -> None:
    """UserError (prefixed by `what`) when the grid covering a and b is over BUDGETS.map_cells."""
    nx, ny = covering_box(config, a, b)[1]
    side = math.sqrt(BUDGETS.map_cells.limit) * config.cell - 2 * config.margin
    BUDGETS.map_cells.check(f"{what}the sonar map over start {a[0]:g} {a[1]:g} and goal {b[0]:g} {b[1]:g} "
                            f"(plus {config.margin:g} m round) at {config.cell:g} m cells is", nx * ny,
                            f"use a nearer goal (start and goal at most about {side:.0f} m apart each way)")


class OccupancyGrid:
    """A log-odds grid of shape (nx, ny) with its corner at `origin` [m] (module docstring)."""

    def __init__(self, config: GridConfig, origin: tuple[float, float], shape: tuple[int, int]) -> None:
        if not (len(shape) == 2 and min(shape) > 0):
            raise ValueError(f"grid shape must be two positive counts, got {shape}")
        self.config = config
        self.origin = (float(origin[0]), float(origin[1]))  # [m] world xy of cell (0, 0)'s corner
        self.logodds: FloatArray = np.zeros(tuple(int(n) for n in shape))

    @classmethod
    def covering(cls, config: GridConfig, a: tuple[float, float], b: tuple[float, float]) -> OccupancyGrid:
        """A grid over the box of points a and b [m] widened by config.margin
        (UserError over BUDGETS.map_cells: check_map_budget says so before a run starts)."""
        lo, shape = covering_box(config, a, b)
        check_map_budget(config, a, b)
        return cls(config, (float(lo[0]), float(lo[1])), shape)

    @property
    def shape(self) -> tuple[int, int]:
        return (int(self.logodds.shape[0]), int(self.logodds.shape[1]))

    def centres(self, i: IntArray, j: IntArray) -> FloatArray:
        """(..., 2) world xy [m] of the centres of cells (i, j)."""
        c = self.config.cell
        return np.stack([self.origin[0] + (i + 0.5) * c, self.origin[1] + (j + 0.5) * c], axis=-1)

    def cell_of(self, xy: tuple[float, float]) -> tuple[int, int]:
        """(i, j) of the cell holding world point xy, clipped into the grid."""
        c = self.config.cell
        i = int(math.floor((xy[0] - self.origin[0]) / c))
        j = int(math.floor((xy[1] - self.origin[1]) / c))
        return (min(max(i, 0), self.shape[0] - 1), min(max(j, 0), self.shape[1] - 1))

    def window(self, xy: tuple[float, float], radius: float) -> tuple[slice, slice]:
        """Index slices of the cells within a square of half-side radius [m] round xy."""
        c = self.config.cell
        lo = [int(math.floor((xy[k] - radius - self.origin[k]) / c)) for k in range(2)]
        hi = [int(math.floor((xy[k] + radius - self.origin[k]) / c)) + 1 for k in range(2)]
        return tuple(slice(min(max(lo[k], 0), self.shape[k]), min(max(hi[k], 0), self.shape[k]))
                     for k in range(2))  # type: ignore[return-value]

    def add(self, index: tuple[slice, slice], evidence: FloatArray) -> None:
        """Add log-odds `evidence` to the cells of `index`, clamped to [l_min, l_max]."""
        block = self.logodds[index] + evidence
        self.logodds[index] = np.clip(block, self.config.l_min, self.config.l_max)

    def forget(self, keep: float, centre: tuple[float, float] = (0.0, 0.0), spare: float = 0.0) -> None:
        """Scale the occupied evidence (log-odds > 0) by keep in [0, 1], old echoes fading,
        except in cells whose centre lies within `spare` [m] of `centre`."""
        if not (0.0 <= keep <= 1.0 and spare >= 0.0):
            raise ValueError(f"forget: keep must be in [0, 1] and spare >= 0, got {keep}, {spare}")
        i, j = np.ogrid[:self.shape[0], :self.shape[1]]
        c = self.config.cell
        dx = self.origin[0] + (i + 0.5) * c - centre[0]
        dy = self.origin[1] + (j + 0.5) * c - centre[1]
        self.logodds[(self.logodds > 0) & (dx ** 2 + dy ** 2 > spare ** 2)] *= keep

    def probability(self) -> FloatArray:
        """(nx, ny) p(occupied) of every cell."""
        return 1.0 / (1.0 + np.exp(-self.logodds))

    def occupied(self) -> np.ndarray:
        """(nx, ny) bool: cells believed to be obstacles (log-odds above config.occupied)."""
        return self.logodds > self.config.occupied
