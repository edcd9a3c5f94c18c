"""The inverse sensor model of one 15 deg sonar sector: what a reading says about the cells.

A sector k covers goal-frame angles [15 k, 15 (k+1)) deg from the sensor
(core/interfaces.py); a cell belongs to the sector its centre's bearing falls
in, at distance d from the sensor. For a reading r:
- an echo (finite r <= max_range): cells with d < r - depth/2 become freer
  (l_free: the sound crossed them and came back from farther), cells with
  |d - r| <= depth/2 more occupied (l_occupied: the arc at the range, the
  wedge's width, `depth` deep: the range's resolution, a 16-cycle burst is
  5.6 cm and the noise 1 % + 5 mm). The arc holds one reflector somewhere
  along its width, so a cell's share falls as the arc widens: arcs wider
  than full_arc (the wedge at about 1 m) add l_occupied x full_arc / width.
  Without it, far readings (a 15 deg arc is 0.65 m wide at 2.5 m) join
  neighbouring objects into walls that no nearer reading can clear, since a
  wedge that holds an object is never cleared beyond it;
- no echo (inf, or beyond max_range): only cells with d <= no_echo_range,
  and only weakly (l_no_echo, a quarter of l_free by default);
- NaN: the sector was not read; nothing changes.

Why "no echo" is weak and short (specular loss, docs/sonar.md): a smooth
face answers only when its normal is in the beam. The acoustic sonar loses a
smooth 0.6 m carton beyond 22 deg of incidence at 1 m (16.5 deg at 1.5 m,
14.5 deg at 2 m) and a long smooth wall from 45 deg, at any range, and drops
2 % of its pings. Silence is therefore consistent with a smooth face met
obliquely at 0.3 m as well as at 3 m: it cannot clear far cells, and must not
overwrite an obstacle that direct echoes have built up: a cell at the clamp
(3.5) takes 29 silent readings to fall below the obstacle threshold (0.62),
against 8 readings whose echo comes from beyond it. Only a diffuse
(corrugated) object is heard at every incidence; silence does rule those
out, which is the weak evidence kept. The distance is R_x = 1.5 m, the
tricycle net's reactive range (core/params.MAX_RANGE): beyond it the beam is
wider than a carton, so a silent sector says least.
The beam is wider than the sector (40 deg each way, main lobe 9.7 deg):
the acoustic sonar's sector range is the first arrival in that beam, so a
carton is heard at its nearest point's range in the sectors beside it too
(a box of 33 deg seen 84 deg wide at 1 m), and phantom arcs would wall off
the gaps between cartons. Such a run of adjacent sectors with equal ranges
is one reflector, a "region of constant depth" (Leonard and Durrant-Whyte
1992): its `trim` outer sectors at each end draw no arc (they still free
the cells short of the range), per sonar mode (TRIM).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from bulletnav.core.arrays import BoolArray, FloatArray
from bulletnav.core.interfaces import N_SECTORS, SECTOR_WIDTH
from bulletnav.core.mapping.grid import GridConfig, OccupancyGrid
from bulletnav.core.params import MAX_RANGE

# [sectors] trimmed at each end of a run of equal ranges, per sonar mode: the acoustic beam
# widens a carton by about 25 deg each side at 1 m, 20 at 2 m (docs/sonar.md: 84.5 deg
# for a 33.4 deg box at 1 m); the rules and webots cones (12.5 deg half-angle) by one
# cone half-angle (58.5 deg for it); the ideal sonar's sectors are exact
TRIM = {"realistic": 2, "rules": 1, "webots": 1, "ideal": 0}


@dataclass(frozen=True)
class SectorModel:
    """Geometry of the inverse model (module docstring); the evidence weights are the grid's."""
    depth: float = 0.1  # [m] thickness of the occupied arc at an echo's range
    max_range: float = 3.0  # [m] an echo farther than this counts as none (the sonar listens to 3 m)
    no_echo_range: float = MAX_RANGE["tricycle"]  # [m] a silent sector frees cells up to this only
    full_arc: float = 0.27  # [m] arcs up to this wide (the wedge at 1 m) give every cell l_occupied
    trim: int = 0  # [sectors] a run of equal ranges draws no arc in this many sectors at each end
    same_abs: float = 0.03  # [m] two sectors' ranges are "equal" within same_abs + same_rel x range
    same_rel: float = 0.02  # [-]

    @classmethod
    def for_sonar(cls, mode: str) -> SectorModel:
        """The inverse of the sonar model `mode` (runner/options.SONARS): how many sectors at
        each end of a run of equal ranges are the beam's widening (module docstring)."""
        return cls(trim=TRIM.get(mode, 0))

    def __post_init__(self) -> None:
        if not (math.isfinite(self.depth) and self.depth > 0):
            raise ValueError(f"SectorModel.depth must be finite and > 0 [m], got {self.depth}")
        if not (math.isfinite(self.full_arc) and self.full_arc > 0):
            raise ValueError(f"SectorModel.full_arc must be finite and > 0 [m], got {self.full_arc}")
        if not (self.trim >= 0 and self.same_abs >= 0 and self.same_rel >= 0):
            raise ValueError(f"SectorModel needs trim, same_abs, same_rel >= 0: {self.trim}, "
                             f"{self.same_abs}, {self.same_rel}")
        if not (0 < self.no_echo_range <= self.max_range < math.inf):
            raise ValueError("SectorModel needs 0 < no_echo_range <= max_range < inf [m]: "
                             f"{self.no_echo_range}, {self.max_range}")


def arc_sectors(ranges: FloatArray, model: SectorModel) -> BoolArray:
    """(24,) bool: the sectors whose echo draws an occupied arc. Runs of adjacent sectors
    with equal ranges (one reflector heard over the beam's width, a region of constant
    depth) lose model.trim sectors at each end, keeping at least their middle one (two
    for an even run)."""
    r = np.asarray(ranges, float)
    echo = np.isfinite(r) & (r <= model.max_range)
    keep: BoolArray = np.asarray(echo, bool).copy()
    if model.trim == 0 or not echo.any():
        return keep
    nxt = np.roll(r, -1)
    with np.errstate(invalid="ignore"):
        same = echo & np.roll(echo, -1) & (np.abs(nxt - r) <= model.same_abs + model.same_rel * np.minimum(r, nxt))
    if same.all():
        return keep  # one range all round: nothing to tell its middle by
    first = int(np.argmin(same))  # sector k and k + 1 differ here: no run wraps past it
    k = first + 1
    while k <= first + N_SECTORS:
        n = 1
        while same[(k + n - 1) % N_SECTORS] and n < N_SECTORS:
            n += 1
        cut = min(model.trim, (n - 1) // 2)
        for m in list(range(cut)) + list(range(n - cut, n)):
            keep[(k + m) % N_SECTORS] = False
        k += n
    return keep


def sector_evidence(grid: OccupancyGrid, d: FloatArray, r: FloatArray, model: SectorModel,
                    draws: BoolArray | None = None) -> FloatArray:
    """Log-odds to add to cells at distances d [m] whose sector read r [m] (same shapes);
    `draws` (same shape, default all): may this sector's echo draw its arc (arc_sectors)?"""
    cfg = grid.config
    echo = np.isfinite(r) & (r <= model.max_range)
    silent = ~np.isnan(r) & ~echo
    with np.errstate(invalid="ignore"):
        free = echo & (d < r - model.depth / 2)
        arc = echo & (np.abs(d - r) <= model.depth / 2)
    if draws is not None:
        arc &= draws
    out = np.zeros_like(d)
    out[free] = cfg.l_free
    out[arc] = cfg.l_occupied * np.minimum(1.0, model.full_arc / (r[arc] * SECTOR_WIDTH))
    out[silent & (d <= model.no_echo_range)] = cfg.l_no_echo
    return out


def map_scan(grid: OccupancyGrid | None, config: GridConfig, centre: tuple[float, float],
             goal: tuple[float, float], sensor: tuple[float, float], gamma: float,
             ranges: FloatArray, model: SectorModel) -> OccupancyGrid:
    """The episode's grid with one more scan in it (update_scan); made on the first scan,
    covering `centre` and the goal [m]."""
    if grid is None:
        grid = OccupancyGrid.covering(config, centre, goal)
    update_scan(grid, sensor, gamma, np.asarray(ranges, float), model)
    return grid


def update_scan(grid: OccupancyGrid, sensor: tuple[float, float], gamma: float,
                ranges: FloatArray, model: SectorModel) -> None:
    """Add one scan's evidence: 24 sector ranges [m] (NaN = not read) from a sensor at
    world xy `sensor` [m] whose sector 0 starts at world direction gamma [rad]."""
    r = np.asarray(ranges, float)
    if r.shape != (N_SECTORS,):
        raise ValueError(f"a scan has {N_SECTORS} sector ranges, got shape {r.shape}")
    echoes = r[np.isfinite(r) & (r <= model.max_range)]
    reach = max(model.no_echo_range, float(echoes.max()) + model.depth / 2 if len(echoes) else 0.0)
    index = grid.window(sensor, reach)
    ii, jj = np.meshgrid(np.arange(grid.shape[0])[index[0]], np.arange(grid.shape[1])[index[1]],
                         indexing="ij")
    rel = grid.centres(ii, jj) - np.asarray(sensor, float)
    d = np.hypot(rel[..., 0], rel[..., 1])
    bearing = np.mod(np.arctan2(rel[..., 1], rel[..., 0]) - gamma, 2 * math.pi)
    sector = np.minimum((bearing // SECTOR_WIDTH).astype(int), N_SECTORS - 1)
    evidence = sector_evidence(grid, d, r[sector], model, arc_sectors(r, model)[sector])
    evidence[d > reach] = 0.0
    grid.add(index, evidence)
