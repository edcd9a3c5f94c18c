"""Memory ranges: the 24 sector ranges read back from the robot's own occupancy grid.

The map net (issue 17, "a richer context") sees, beside the sonar's 24 sector
ranges, the same 24 sectors read from the sonar occupancy grid the robot has
built so far (core/mapping/grid.py, inverse.py, as `--navigator grid` builds
it, at the pose the robot believes). Sector k covers goal-frame angles
[15 k, 15 (k+1)) deg seen from the sonar head, as the sonar's sectors do
(core/interfaces.py); its memory range is the distance from the sonar head
to the centre of the nearest occupied cell (log-odds above the grid's
threshold) whose centre's bearing falls in the sector, out to `reach`; inf
when the sector holds none. What the map remembers and the sonar no longer
hears (a smooth face met obliquely, a wall left behind, the far side of a
cup) is what these ranges add.

Net coding: equations 1-2 of the paper with R_x = MEMORY_RANGE (the sonar's
listening range, 3 m), core/representation.transform_ranges.
"""
from __future__ import annotations

import math

import numpy as np

from bulletnav.core.arrays import FloatArray
from bulletnav.core.interfaces import N_SECTORS, SECTOR_WIDTH
from bulletnav.core.mapping.grid import OccupancyGrid
from bulletnav.core.mapping.inverse import SectorModel

MEMORY_RANGE = SectorModel().max_range  # [m] memory ranges reach as far as the sonar listens (3 m)


def memory_ranges(grid: OccupancyGrid, sensor: tuple[float, float], gamma: float,
                  reach: float = MEMORY_RANGE) -> FloatArray:
    """(24,) [m] per goal-frame sector (sector 0 starts at world direction gamma [rad], seen
    from world xy `sensor` [m]): distance to the nearest occupied cell centre within reach,
    inf where there is none (module docstring)."""
    if not (math.isfinite(reach) and reach > 0):
        raise ValueError(f"memory_ranges needs a finite reach > 0 [m], got {reach}")
    out = np.full(N_SECTORS, math.inf)
    index = grid.window(sensor, reach)
    occ = grid.occupied()[index]
    if not occ.any():
        return out
    ii, jj = np.nonzero(occ)
    rel = grid.centres(ii + index[0].start, jj + index[1].start) - np.asarray(sensor, float)
    d = np.hypot(rel[:, 0], rel[:, 1])
    near = d <= reach
    bearing = np.mod(np.arctan2(rel[near, 1], rel[near, 0]) - gamma, 2 * math.pi)
    sector = np.minimum((bearing // SECTOR_WIDTH).astype(int), N_SECTORS - 1)
    np.minimum.at(out, sector, d[near])
    return out
