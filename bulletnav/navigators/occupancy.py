"""The model-based baseline: a sonar occupancy grid and A* on it ("occupancy grid (model-based)").

Each step the navigator
1. maps: the 24 sector ranges update a log-odds grid (core/mapping) through
   the inverse of the episode's sonar model (--sonar), from the sonar
   position the robot BELIEVES (odometry in the lab setting: drift smears
   the map, as it did for the model-based methods the paper calls "slow
   and unsure");
2. plans: weighted 8-connected A* from the believed position (the tricycle's
   footprint centre) to the goal on the cost grid, obstacles inflated by the
   robot's radius (the tricycle: its footprint's half-diagonal, from
   TricycleParams; the point robot: the 0.1 m margin VFH keeps). It replans
   every `replan_every` steps (default 1: every step) and at once when a
   cell of the current path becomes blocked, but keeps its path unless the
   new one is cheaper by 15 %. No path: it plans again without the
   heading's constraint (below), then halves the occupied evidence farther
   than 1 m and plans again (up to 3 times: phantom walls of the wide beam
   fade, what it hears now stays), then plans with the inflation beyond the
   tricycle's half-width a steep charge instead of a wall, and if the goal
   is still walled off heads straight for it. Cells
   inside the two full-lock circles of the forward-only tricycle and behind
   it are blocked, so that a path leaves along the heading;
3. follows: the tricycle by pure pursuit (lookahead along the path, the
   steering angle atan(2 L sin(alpha) / d) clamped to the steering limit)
   at its speed; the point robot steps `step` towards the point `step`
   along the path.
last_outputs = (path cost, path corners, replanned 0/1, fallback level 0-6).
"""
from __future__ import annotations

import math

import numpy as np

from bulletnav.core.geometry import Pose2, wrap_angle
from bulletnav.core.interfaces import Observation, PointCommand, TricycleCommand
from bulletnav.core.mapping.grid import GridConfig, OccupancyGrid
from bulletnav.core.mapping.inverse import SectorModel, map_scan
from bulletnav.core.mapping.plan import CostConfig, GridPath, astar, cost_grid, open_disc, path_cost, shortcut
from bulletnav.core.params import CONTEXT_STEP, GOAL_TOLERANCE, ROBOT_KINDS, TRICYCLE_SPEED
from bulletnav.core.robot.kinematics import TricycleParams, ahead_xy, pursuit_steer
from bulletnav.core.world.model import Task
from bulletnav.navigators.classical import ClassicalNavigator, world_goal_bearing
from bulletnav.navigators.registry import register_navigator

POINT_MARGIN = 0.1  # [m] the point robot plans for a disc this wide (VFH's margin round the point)
LOOKAHEAD = 0.5  # [m] pure pursuit's lookahead along the path
ESCAPE_COST = 20.0  # [-] cost per metre of an inflated cell the robot may plan out of
FALLBACK_BAND_COST = 40.0  # [-] the inflation's charge when no path clears it
HYSTERESIS = 0.15  # [-] a new path replaces the current one only if cheaper by this share
DEVIATION = 0.3  # [m] farther than this off its path, the robot takes a new one
FORGET, FORGET_TRIES = 0.5, 3  # no path: keep this share of the occupied evidence, at most so often
KEEP_NEAR = 1.0  # [m] ... of the cells farther than this from the robot (what it hears now stays)


@register_navigator("grid", robots=ROBOT_KINDS, takes=("robot_kind", "step", "speed", "urdf", "sonar"))
class OccupancyGridNavigator(ClassicalNavigator):
    """Map, plan, follow (module docstring)."""
    name = "grid"
    label = "occupancy grid (model-based)"

    def __init__(self, robot_kind: str = "point", step: float = CONTEXT_STEP, speed: float = TRICYCLE_SPEED,
                 urdf: str | None = None, sonar: str = "realistic", grid: GridConfig | None = None,
                 sensor: SectorModel | None = None,
                 replan_every: int = 1, lookahead: float = LOOKAHEAD) -> None:
        super().__init__(robot_kind, step, speed)
        if not (replan_every >= 1 and math.isfinite(lookahead) and lookahead > 0):
            raise ValueError(f"grid navigator needs replan_every >= 1 and lookahead > 0: "
                             f"{replan_every}, {lookahead}")
        self.params = TricycleParams.from_urdf(urdf) if robot_kind == "tricycle" else None
        self.grid_config, self.sensor = grid or GridConfig(), sensor or SectorModel.for_sonar(sonar)
        # the tricycle: its footprint's half-diagonal, plus half a cell (obstacle cells' centres
        # lie up to that far from the surface they hold)
        radius = (math.hypot(self.params.length, self.params.width) / 2 + self.grid_config.cell / 2
                  if self.params is not None else POINT_MARGIN)
        self.costs = CostConfig(radius=radius)
        # [m] the fallback's wall: the tricycle's half-width (it passes a gap it fits lengthwise)
        self.narrow = self.params.width / 2 + self.grid_config.cell / 2 if self.params is not None else 0.0
        self.replan_every, self.lookahead = int(replan_every), float(lookahead)
        self.reset(None)

    @property
    def map_config(self) -> GridConfig:
        """The sonar map's grid (the CLI checks its size against BUDGETS.map_cells first)."""
        return self.grid_config

    def reset(self, task: Task | None) -> None:
        super().reset(task)
        self.grid: OccupancyGrid | None = None
        self.path: np.ndarray | None = None  # (n, 2) [m] world points, planning point first
        self.cells: np.ndarray | None = None  # (n, 2) the path's cells
        self.since_plan = 0
        self.fallback = 0
        self._path_cost = math.inf  # [m x cost] of the current path
        self._lock = np.zeros((0, 0), bool)  # cells blocked by the heading (this step's _behind_lock)

    def decide(self, obs: Observation) -> PointCommand | TricycleCommand:
        sensor = ahead_xy(obs.pose, self.params.sonar_offset if self.params else 0.0)
        here = ahead_xy(obs.pose, self.params.footprint_offset if self.params else 0.0)
        self.grid = map_scan(self.grid, self.grid_config, here, obs.goal, sensor, world_goal_bearing(obs),
                             obs.ranges, self.sensor)
        replanned = self._maybe_replan(obs.pose, here, obs.goal)
        self.last_inputs = np.asarray(obs.ranges, float)
        n = 0 if self.path is None else len(self.path)
        self.last_outputs = np.array([self._path_cost, n, float(replanned), self.fallback])
        return self._follow(obs, here)

    # ---- planning -----------------------------------------------------------------------------

    def _maybe_replan(self, pose: Pose2, here: tuple[float, float], goal: tuple[float, float]) -> bool:
        """Plan anew when due or when the path is blocked; keep the current path unless
        the new one is cheaper by more than HYSTERESIS (replanning flips between
        equally good ways round an object otherwise). True when a search ran."""
        assert self.grid is not None
        self.since_plan += 1
        self._lock = self._behind_lock(pose)
        cost = self._opened(cost_grid(self.grid.probability(), self.grid.occupied(), self.grid_config.cell,
                                      self.costs), here, goal)
        kept = self._remaining(cost, here)
        if math.isfinite(kept) and self.since_plan < self.replan_every:
            return False
        self.since_plan = 0
        found, cost = self._search(cost, here, goal)
        if found is not None and math.isfinite(kept) and kept <= found.cost * (1 + HYSTERESIS):
            self._path_cost = kept
            return True
        self._adopt(found, cost, here, goal)
        return True

    def _opened(self, cost: np.ndarray, here: tuple[float, float], goal: tuple[float, float]) -> np.ndarray:
        """cost with the inflation round the robot and the goal opened (plan.open_disc), the
        cells the tricycle cannot reach from its heading blocked (_behind_lock)."""
        assert self.grid is not None
        cell, occupied = self.grid_config.cell, self.grid.occupied()
        cost = open_disc(cost, occupied, self.grid.cell_of(here), self.costs.radius / cell, ESCAPE_COST)
        cost = open_disc(cost, occupied, self.grid.cell_of(goal), GOAL_TOLERANCE[self.robot_kind] / cell,
                         ESCAPE_COST)
        cost[self._lock] = math.inf
        return cost

    def _behind_lock(self, pose: Pose2) -> np.ndarray:
        """(nx, ny) bool: cells a forward-only tricycle cannot reach without a loop: those
        inside the circles its footprint centre sweeps at full lock either way, and those
        behind its rear axle within the two circles' span (the point robot: none).
        Blocking them makes A* leave along the heading."""
        assert self.grid is not None
        out = np.zeros(self.grid.shape, bool)
        if self.params is None:
            return out
        r_min, a = self.params.min_turn_radius, self.params.footprint_offset
        reach = math.hypot(r_min, a) - self.grid_config.cell / 2
        i, j = np.ogrid[:self.grid.shape[0], :self.grid.shape[1]]
        c = self.grid.config.cell
        x, y = (i + 0.5) * c - (pose.x - self.grid.origin[0]), (j + 0.5) * c - (pose.y - self.grid.origin[1])
        for side in (-1.0, 1.0):
            cx, cy = -side * r_min * math.sin(pose.theta), side * r_min * math.cos(pose.theta)
            out |= (x - cx) ** 2 + (y - cy) ** 2 < reach ** 2
        behind = x * math.cos(pose.theta) + y * math.sin(pose.theta) < 0
        return out | (behind & (x ** 2 + y ** 2 < (2 * r_min) ** 2))

    def _remaining(self, cost: np.ndarray, here: tuple[float, float]) -> float:
        """Cost of the current path from its cell nearest `here` (trimmed to it); inf when
        there is none, it is blocked, or the robot is more than DEVIATION off it."""
        if self.cells is None:
            return math.inf
        assert self.grid is not None
        centres = self.grid.centres(self.cells[:, 0], self.cells[:, 1])
        gaps = np.hypot(*(centres - np.asarray(here)).T)
        k = int(np.argmin(gaps))
        if gaps[k] > DEVIATION:
            return math.inf
        kept = path_cost(cost, self.cells[k:], self.grid_config.cell)
        if math.isfinite(kept):
            self._set_path(self.cells[k:], cost, here, self.path[-1] if self.path is not None else here)
        return kept

    def _set_path(self, cells: np.ndarray, cost: np.ndarray, here: tuple[float, float],
                  goal: tuple[float, float]) -> None:
        """Follow A*'s cells, as the polyline of their corners (plan.shortcut) from here to goal."""
        assert self.grid is not None
        corners = cells[shortcut(cost, cells)]
        points = self.grid.centres(corners[:, 0], corners[:, 1])
        points[0] = here
        if len(points) > 1:
            points[-1] = goal
        self.cells, self.path = cells, points

    def _search(self, cost: np.ndarray, here: tuple[float, float],
                goal: tuple[float, float]) -> tuple[GridPath | None, np.ndarray]:
        """A* on cost; failing that (fallback levels): 1 without the heading's lock; 2..
        after forgetting half of the occupied evidence farther than KEEP_NEAR (up to
        FORGET_TRIES times); then on the steep grid. The path and the cost grid it was
        found on."""
        assert self.grid is not None
        grid = self.grid
        start, end = grid.cell_of(here), grid.cell_of(goal)
        self.fallback = 0
        found = astar(cost, start, end, grid.config.cell)
        while found is None and self.fallback <= FORGET_TRIES:
            if self.fallback > 0:
                grid.forget(FORGET, here, KEEP_NEAR)
            self.fallback += 1
            self._lock[:] = False
            cost = self._opened(cost_grid(grid.probability(), grid.occupied(), grid.config.cell, self.costs),
                                here, goal)
            found = astar(cost, start, end, grid.config.cell)
        if found is None:
            self.fallback = FORGET_TRIES + 2
            steep = CostConfig(radius=self.narrow, band=self.costs.radius + self.costs.band - self.narrow,
                               band_cost=FALLBACK_BAND_COST)
            cost = self._opened(cost_grid(grid.probability(), grid.occupied(), grid.config.cell, steep), here, goal)
            found = astar(cost, start, end, grid.config.cell)
        return found, cost

    def _adopt(self, found: GridPath | None, cost: np.ndarray, here: tuple[float, float],
               goal: tuple[float, float]) -> None:
        """Follow `found` from now on (None: no path, head for the goal, the last fallback level)."""
        assert self.grid is not None
        if found is None:
            self.fallback, self.path, self.cells, self._path_cost = FORGET_TRIES + 3, None, None, math.inf
            return
        self._set_path(found.cells, cost, here, goal)
        self._path_cost = found.cost

    # ---- following ----------------------------------------------------------------------------

    def _target(self, here: tuple[float, float], ahead: float) -> np.ndarray:
        """The point `ahead` [m] along the path from the point of it nearest `here`."""
        assert self.path is not None
        pts, x = self.path, np.asarray(here, float)
        if len(pts) == 1:
            return pts[0]
        seg = np.diff(pts, axis=0)
        length = np.hypot(*seg.T)
        t = np.clip(np.einsum("ij,ij->i", x - pts[:-1], seg) / np.maximum(length, 1e-12) ** 2, 0.0, 1.0)
        foot = pts[:-1] + t[:, None] * seg
        k = int(np.argmin(np.hypot(*(foot - x).T)))
        run = np.concatenate([[0.0], np.cumsum(length[k:])]) - t[k] * length[k]
        m = int(np.searchsorted(run, ahead))
        if m >= len(run):
            return pts[-1]
        u = (ahead - run[m - 1]) / max(length[k + m - 1], 1e-12)
        return pts[k + m - 1] + u * seg[k + m - 1]

    def _follow(self, obs: Observation, here: tuple[float, float]) -> PointCommand | TricycleCommand:
        target = np.asarray(obs.goal, float) if self.path is None else self._target(
            here, self.step if self.robot_kind == "point" else self.lookahead)
        if self.robot_kind == "point":
            direction = math.atan2(target[1] - here[1], target[0] - here[0])
            return PointCommand(float(wrap_angle(direction)), min(self.step, obs.goal_distance))
        assert self.params is not None
        steer = pursuit_steer(obs.pose, target, self.params.wheelbase, self.params.max_steer, min_chord=1e-6)
        return TricycleCommand(steer, self.speed)
