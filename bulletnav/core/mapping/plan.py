"""Weighted 8-connected A* on a cost grid, and the cost grid of an occupancy map.

`astar(cost, start, goal, cell)`: each cell has a cost per metre (>= some
c_min > 0; inf = blocked); a move between neighbours costs its length (cell
or cell sqrt 2) times the mean of the two cells' costs. The heuristic is the
octile distance times c_min, admissible and consistent, so the path found is
a cheapest one. A boolean free grid's 8-connected shortest path is the
special case cost = 1 (free) / inf (blocked): the returned cost is then the
path's length in metres. It is written so that it can take the place of
core/world/cspace.grid_shortest_path (branch `suite`, the world metrics) when
the two are unified. Diagonal moves past a blocked orthogonal neighbour are
refused unless cut_corners (a body cannot squeeze through a corner touch).
Ties break on the lower flat index, so the same grid gives the same path.

`cost_grid`: from p(occupied) and the obstacle cells, inflated by the
robot's radius (blocked), a soft band beyond it and a small charge for
uncertain cells, so that paths keep off what the sonar has heard.
Pure numpy and heapq.
"""
from __future__ import annotations

import heapq
import math
from dataclasses import dataclass

import numpy as np
from scipy.ndimage import distance_transform_edt

from bulletnav.core.arrays import BoolArray, FloatArray

SQRT2 = math.sqrt(2.0)
_MOVES = [(di, dj) for di in (-1, 0, 1) for dj in (-1, 0, 1) if (di, dj) != (0, 0)]


@dataclass(frozen=True)
class GridPath:
    cells: np.ndarray  # (n, 2) int: (i, j) from start to goal
    cost: float  # [m x cost] the summed move costs (cost 1 everywhere: the length [m])


def astar(cost: FloatArray, start: tuple[int, int], goal: tuple[int, int], cell: float,
          cut_corners: bool = False) -> GridPath | None:
    """The cheapest 8-connected path from cell start to cell goal (module docstring);
    None when the goal cannot be reached or either end is blocked."""
    c = np.asarray(cost, float)
    finite = np.isfinite(c)
    if not (finite.any() and np.all(c[finite] > 0)):
        raise ValueError("astar needs some finite cell costs, all > 0")
    w = c.shape[1] + 2
    padded = np.full((c.shape[0] + 2, w), math.inf)
    padded[1:-1, 1:-1] = c
    flat = padded.ravel().tolist()
    s, g = (start[0] + 1) * w + start[1] + 1, (goal[0] + 1) * w + goal[1] + 1
    if not (math.isfinite(flat[s]) and math.isfinite(flat[g])):
        return None
    parent = _search(flat, w, s, g, cell, float(c[finite].min()), cut_corners)
    if parent is None:
        return None
    return _unwind(parent, c, w, s, g, cell)


def _search(flat: list[float], w: int, s: int, g: int, cell: float, cmin: float,
            cut_corners: bool) -> list[int] | None:
    """A* over the padded flat grid; the parent of every settled index (or None)."""
    gi, gj = divmod(g, w)
    scale = cell * cmin
    moves = [(di * w + dj, cell * (SQRT2 if di and dj else 1.0), di * w if di and dj else 0, dj)
             for di, dj in _MOVES]
    best, parent = [math.inf] * len(flat), [-1] * len(flat)
    best[s] = 0.0
    heap = [(0.0, 0.0, s)]
    inf = math.inf
    while heap:
        _, gk, k = heapq.heappop(heap)
        if k == g:
            return parent
        if gk > best[k]:
            continue
        ck = flat[k]
        for off, length, side_i, side_j in moves:
            n = k + off
            cn = flat[n]
            if cn == inf or (side_i and not cut_corners and (flat[k + side_i] == inf or flat[k + side_j] == inf)):
                continue
            ng = gk + length * (ck + cn) * 0.5
            if ng < best[n]:
                best[n], parent[n] = ng, k
                ni, nj = divmod(n, w)
                di, dj = abs(ni - gi), abs(nj - gj)
                heapq.heappush(heap, (ng + scale * (max(di, dj) + (SQRT2 - 1) * min(di, dj)), ng, n))
    return None


def _unwind(parent: list[int], cost: FloatArray, w: int, s: int, g: int, cell: float) -> GridPath:
    """The path from s to g (padded flat indices, row width w) through the parents, with
    its cost on the unpadded grid."""
    chain = [g]
    while chain[-1] != s:
        chain.append(parent[chain[-1]])
    chain.reverse()
    ij = np.array([divmod(k, w) for k in chain], int) - 1
    return GridPath(ij, path_cost(cost, ij, cell))


def path_cost(cost: FloatArray, cells: np.ndarray, cell: float) -> float:
    """The summed move costs of a path of 8-connected cells (n, 2) on `cost` (inf if blocked),
    as astar counts them."""
    c = np.asarray(cost, float)[cells[:, 0], cells[:, 1]]
    if len(cells) < 2:
        return float(0.0 if np.all(np.isfinite(c)) else math.inf)
    diagonal = np.abs(np.diff(cells, axis=0)).sum(axis=1) == 2
    return float(np.sum(np.where(diagonal, SQRT2, 1.0) * cell * (c[1:] + c[:-1]) / 2))


def shortcut(cost: FloatArray, cells: np.ndarray, reach: int = 20) -> np.ndarray:
    """Indices into `cells` (an A* path) of the corners left after cutting the staircase:
    from each kept corner, the farthest later cell within `reach` steps whose straight line
    crosses no cell costlier than the path's own dearest cell between them."""
    c = np.asarray(cost, float)
    on_path = c[cells[:, 0], cells[:, 1]]
    kept, i, n = [0], 0, len(cells)
    while i < n - 1:
        for j in range(min(n - 1, i + reach), i, -1):
            if j == i + 1 or _line_within(c, cells[i], cells[j], float(on_path[i:j + 1].max())):
                break
        kept.append(j)
        i = j
    return np.array(kept, int)


def _line_within(cost: FloatArray, a: np.ndarray, b: np.ndarray, limit: float) -> bool:
    """Do the cells on the straight line from cell a to cell b all cost at most limit?"""
    m = 2 * int(np.abs(b - a).max()) + 1
    t = np.linspace(0.0, 1.0, m)[:, None]
    ij = np.rint(a + t * (b - a)).astype(int)
    return bool(np.all(cost[ij[:, 0], ij[:, 1]] <= limit))


@dataclass(frozen=True)
class CostConfig:
    """How an occupancy map becomes a cost per metre (1 = known free, inf = blocked)."""
    radius: float  # [m] inflation: a cell centre nearer than this to an obstacle cell is blocked
    band: float = 0.25  # [m] beyond the radius, a soft band of extra cost falling to 0
    band_cost: float = 6.0  # [-] extra cost at the band's inner edge
    uncertain_cost: float = 0.2  # [-] extra cost per unit of p(occupied) (unknown p = 0.5: +0.1)

    def __post_init__(self) -> None:
        values = (self.radius, self.band, self.band_cost, self.uncertain_cost)
        if not all(math.isfinite(v) and v >= 0 for v in values):
            raise ValueError(f"CostConfig values must be finite and >= 0: {values}")


def obstacle_distance(occupied: BoolArray, cell: float, reach: float) -> FloatArray:
    """[m] distance from each cell centre to the nearest occupied cell centre, exact up to
    `reach`, inf beyond (one Euclidean distance transform of the free cells)."""
    if not occupied.any():
        return np.full(occupied.shape, math.inf)
    out = cell * np.asarray(distance_transform_edt(~occupied), float)
    out[out > reach] = math.inf
    return out


def cost_grid(probability: FloatArray, occupied: BoolArray, cell: float, config: CostConfig) -> FloatArray:
    """Cost per metre of each cell: 1 + uncertain_cost p, plus the band's charge; inf
    within config.radius of an obstacle cell."""
    dist = obstacle_distance(occupied, cell, config.radius + config.band)
    cost = 1.0 + config.uncertain_cost * np.asarray(probability, float)
    if config.band > 0:
        cost += config.band_cost * np.clip(1.0 - (dist - config.radius) / config.band, 0.0, 1.0)
    cost[dist < config.radius] = math.inf
    return cost


def open_disc(cost: FloatArray, occupied: BoolArray, centre: tuple[int, int], radius_cells: float,
              value: float) -> FloatArray:
    """A copy of cost where blocked cells within radius_cells of centre that are not obstacles
    themselves cost `value`: the robot may always plan out of the inflation round itself
    (after a smeared echo lands beside it) or into a goal near an object."""
    i, j = np.ogrid[:cost.shape[0], :cost.shape[1]]
    near = (i - centre[0]) ** 2 + (j - centre[1]) ** 2 <= radius_cells ** 2
    out = cost.copy()
    out[near & ~np.isfinite(cost) & ~occupied] = value
    return out
