"""A run-time safety shield from what the robot senses: which steering arcs stay clear.

The obstacles are what the robot believes: the occupied cells of its sonar
occupancy grid (core/mapping/grid.py, built at the pose it believes) and the
echoes of the current scan, each a point. Every one of the 7 steering angles
is held for `horizon` metres on the exact tricycle arc (core/robot/arcs.py,
the arcs the privileged expert rolls on the true map); an arc's free length is
how far along it the footprint rectangle, widened by `margin` on every side,
meets no obstacle point. Points inside the footprint where the robot stands
now are ignored: the robot is there and not in contact, so they are phantoms
of the wide beam or of drift, and would otherwise veto every arc.

choose() keeps the best-ranked arc (the net's order) that is free for the
whole horizon (or up to the goal, if nearer), else the arc with the longest
free length, else None (stop): every arc meets an obstacle within stop_length.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from bulletnav.core.arrays import FloatArray, IntArray
from bulletnav.core.geometry import Pose2
from bulletnav.core.interfaces import SECTOR_WIDTH, STEER_ANGLES
from bulletnav.core.mapping.grid import OccupancyGrid
from bulletnav.core.mapping.inverse import SectorModel, arc_sectors
from bulletnav.core.params import CONTROL_DT, TRICYCLE_SPEED
from bulletnav.core.robot.arcs import arc_frames
from bulletnav.core.robot.kinematics import TricycleParams, ahead_xy

ECHO_SAMPLES = 5  # points per sector across its 15 deg arc (3.75 deg apart: 0.1 m at 1.5 m)


@dataclass(frozen=True)
class ShieldConfig:
    """How far each arc is checked and how close an obstacle may come (module docstring)."""
    horizon: float = 0.6  # [m] each steering angle is held this far (10 control steps)
    margin: float = 0.05  # [m] obstacle points must stay this far outside the footprint
    stop_length: float = TRICYCLE_SPEED * CONTROL_DT  # [m] best arc free for less: stop
    commit: float = 0.18  # [m] the escape is checked from this far along each arc (3 steps)
    # [m] ... a full-lock arc this long must stay free (pi x 0.4 m = 1.26 m: a U-turn); 0 = off,
    # the default: on, corridors narrower than a U-turn were never entered (docs/decisions.md)
    escape: float = 0.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.horizon) and self.horizon > 0):
            raise ValueError(f"ShieldConfig.horizon must be finite and > 0 [m], got {self.horizon}")
        if not (math.isfinite(self.margin) and self.margin >= 0):
            raise ValueError(f"ShieldConfig.margin must be finite and >= 0 [m], got {self.margin}")
        if not (math.isfinite(self.stop_length) and 0 <= self.stop_length <= self.horizon):
            raise ValueError(f"ShieldConfig.stop_length must lie in [0, horizon] [m], got {self.stop_length}")
        if not (0 < self.commit <= self.horizon and math.isfinite(self.escape) and self.escape >= 0):
            raise ValueError(f"ShieldConfig needs 0 < commit <= horizon and escape >= 0 [m]: "
                             f"{self.commit}, {self.escape}")

    def reach(self, body: TricycleParams) -> float:
        """[m] Farthest an obstacle point can be from the footprint centre and still matter."""
        return max(self.horizon, self.commit + self.escape) + math.hypot(body.length, body.width) / 2 + self.margin


def map_points(grid: OccupancyGrid, centre: tuple[float, float], radius: float) -> FloatArray:
    """(K, 2) [m] centres of the occupied cells within a square of half-side radius round centre."""
    index = grid.window(centre, radius)
    i, j = np.nonzero(grid.occupied()[index])
    return grid.centres(i + index[0].start, j + index[1].start).reshape(-1, 2)


def echo_points(sensor: tuple[float, float], gamma: float, ranges: FloatArray, model: SectorModel) -> FloatArray:
    """(M, 2) [m] the current scan's echoes: ECHO_SAMPLES points across each sector's arc at
    its range, from a sensor at world xy `sensor` whose sector 0 starts at world angle gamma;
    only the sectors whose echo draws an arc in the grid too (inverse.arc_sectors)."""
    r = np.asarray(ranges, float)
    sectors = np.flatnonzero(arc_sectors(r, model))
    across = (np.arange(ECHO_SAMPLES) + 0.5) / ECHO_SAMPLES * SECTOR_WIDTH  # (S,)
    angle = gamma + sectors[:, None] * SECTOR_WIDTH + across[None, :]
    dist = r[sectors][:, None]
    pts = np.stack([sensor[0] + dist * np.cos(angle), sensor[1] + dist * np.sin(angle)], axis=-1)
    return np.asarray(pts.reshape(-1, 2), float)


def _inside(points: FloatArray, centre: FloatArray, heading: FloatArray, half: tuple[float, float]) -> np.ndarray:
    """(..., K) bool: point k within the rectangle of half-sides `half` (along, across) [m]
    centred at centre (..., 2) [m] with heading (...) [rad]."""
    rel = points[None, :, :] - centre.reshape(-1, 1, 2)  # (P, K, 2)
    c, s = np.cos(heading).reshape(-1, 1), np.sin(heading).reshape(-1, 1)
    along = rel[..., 0] * c + rel[..., 1] * s
    across = rel[..., 1] * c - rel[..., 0] * s
    out = (np.abs(along) <= half[0]) & (np.abs(across) <= half[1])
    return out.reshape(*heading.shape, len(points))


def nearby(points: FloatArray, pose: Pose2, body: TricycleParams) -> FloatArray:
    """(K, 2) the points outside the footprint at `pose` (inside it: phantoms, module docstring)."""
    pts = np.asarray(points, float).reshape(-1, 2)
    here = np.array(ahead_xy(pose, body.footprint_offset))
    out: FloatArray = pts[~_inside(pts, here, np.array(pose.theta), (body.length / 2, body.width / 2))]
    return out


def _half(body: TricycleParams, config: ShieldConfig) -> tuple[float, float]:
    return (body.length / 2 + config.margin, body.width / 2 + config.margin)


def _free(points: FloatArray, centre: FloatArray, heading: FloatArray, body: TricycleParams,
          config: ShieldConfig) -> FloatArray:
    """(...) [m] free length of each arc of samples centre (..., n, 2), heading (..., n)."""
    step = TRICYCLE_SPEED * CONTROL_DT
    n = centre.shape[-2]
    if len(points) == 0:
        return np.full(centre.shape[:-2], n * step)
    blocked = _inside(points, centre, heading, _half(body, config)).any(axis=-1)  # (..., n)
    first = np.where(blocked.any(axis=-1), np.argmax(blocked, axis=-1), n)
    return np.asarray(first * step, float)


def free_lengths(pose: Pose2, body: TricycleParams, points: FloatArray, config: ShieldConfig) -> FloatArray:
    """(7,) [m] how far along each steering angle's arc the widened footprint meets none of
    `points` (nearby()'s), config.horizon (rounded to control steps) when it never does."""
    centre, heading = arc_frames(pose, body, config.horizon)
    return _free(points, centre, heading, body, config)


def turning_room(pose: Pose2, body: TricycleParams, points: FloatArray, config: ShieldConfig) -> FloatArray:
    """(7,) [m] after config.commit [m] along each arc, how far a full-lock arc to the freer
    side stays clear of `points`, up to config.escape (a U-turn: the robot can still turn
    back); config.escape everywhere when it is 0 (no check)."""
    if config.escape == 0 or len(points) == 0:
        return np.full(len(STEER_ANGLES), config.escape)
    centre, heading = arc_frames(pose, body, config.commit)
    lock = np.array([-body.max_steer, body.max_steer])
    frames = [arc_frames(Pose2(float(c[0] - body.footprint_offset * math.cos(h)),
                               float(c[1] - body.footprint_offset * math.sin(h)), float(h)),
                         body, config.escape, lock) for c, h in zip(centre[:, -1], heading[:, -1], strict=True)]
    free = _free(points, np.stack([f[0] for f in frames]), np.stack([f[1] for f in frames]), body, config)
    return np.asarray(np.minimum(free.max(axis=-1), config.escape), float)  # (7,)


def choose(order: IntArray, free: FloatArray, room: FloatArray, needed: float,
           config: ShieldConfig) -> int | None:
    """The arc to drive, ties to the better ranked (`order`): the best-ranked arc free for
    `needed` [m] with a whole U-turn's room (turning_room); else the arc with the most room
    among those free for `needed`, else among those free for config.commit; else the longest
    free. None (stop) when no arc is free for config.stop_length."""
    ranked = np.asarray(order, np.intp)
    f, r = free[ranked], room[ranked]
    clear = f >= needed - 1e-9
    whole = clear & (r >= config.escape - 1e-9)
    if whole.any():
        return int(ranked[np.argmax(whole)])
    for keep in (clear, f >= config.commit - 1e-9):
        if keep.any():
            return int(ranked[np.argmax(np.where(keep, r, -1.0))])
    best = int(ranked[np.argmax(f)])
    return best if free[best] >= config.stop_length - 1e-9 and free[best] > 0 else None
