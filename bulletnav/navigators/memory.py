"""The map net's memory: the sonar occupancy grid `--navigator grid` builds, read as 24 ranges.

Each decision the scan updates a log-odds grid (core/mapping/grid.py) through
the inverse of the episode's sonar model (core/mapping/inverse.py), from the
sonar head at the pose the robot BELIEVES (odometry in the lab setting), as
navigators/occupancy.py does; then the grid is read back per goal-frame
sector (core/mapping/memory.memory_ranges) and coded by equations 1-2 with
R_x = MEMORY_RANGE. The net sees only what its own sonar told it.
"""
from __future__ import annotations

from bulletnav.core import representation as rep
from bulletnav.core.arrays import FloatArray
from bulletnav.core.geometry import wrap_angle
from bulletnav.core.interfaces import Observation
from bulletnav.core.mapping.grid import GridConfig, OccupancyGrid
from bulletnav.core.mapping.inverse import SectorModel, map_scan
from bulletnav.core.mapping.memory import MEMORY_RANGE, memory_ranges
from bulletnav.core.robot.kinematics import TricycleParams, sonar_xy


class SonarMemory:
    """One episode's sonar map and its memory ranges (module docstring)."""

    def __init__(self, params: TricycleParams, sonar: str = "realistic", grid: GridConfig | None = None) -> None:
        self.params, self.sensor = params, SectorModel.for_sonar(sonar)
        self.grid_config = grid or GridConfig()
        self.grid: OccupancyGrid | None = None
        self.last_ranges: FloatArray | None = None  # [m] the raw memory ranges of the last decision

    def reset(self) -> None:
        self.grid, self.last_ranges = None, None

    def inputs(self, obs: Observation) -> FloatArray:
        """Map this scan, then the 24 coded memory ranges (R_x = MEMORY_RANGE)."""
        sensor = sonar_xy(obs.pose, self.params)
        gamma = float(wrap_angle(obs.pose.theta + obs.goal_bearing))  # as classical.world_goal_bearing
        self.grid = map_scan(self.grid, self.grid_config, sensor, obs.goal, sensor, gamma, obs.ranges, self.sensor)
        self.last_ranges = memory_ranges(self.grid, sensor, gamma)
        return rep.transform_ranges(self.last_ranges, obs.goal_distance, MEMORY_RANGE)
