"""The tricycle teacher (section 6): the context teacher's intent, driven.

The paper's trainer "instinctively drove the vehicle around the objects
keeping in mind its finite turning radius". Here, each step:
  1. the context teacher (core/teachers.py, R_x = 1.5 m) picks a goal-frame
     direction; in the robot frame that is the *intent* e = goal bearing +
     direction;
  2. every one of the 7 steering angles is followed as a constant-curvature
     arc of the rear axle midpoint (core/kinematics.py) for `horizon` metres,
     the footprint (inflated by `margin`) checked every `check_step` metres
     against what the sonar shows: each finite sector range r becomes an arc
     of points at r from the sonar head spanning the whole 15 deg sector (the
     object may be anywhere in it, so the whole arc counts as occupied);
  3. of the arcs free over the whole horizon, the one whose heading change
     after `aim_distance` metres, aim * tan(steer) / wheelbase, comes closest
     to e (the turning radius limits how fast the intent can be met, so a
     sharp intent gives full lock, a slight one a slight steer); ties go to
     the smaller |steer|, then to the left. When no arc is free, the one that
     stays free longest, ties again by the intent.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from bulletnav.core.geometry import wrap_angle
from bulletnav.core.interfaces import DIRECTION_STEP, N_SECTORS, SECTOR_WIDTH, STEER_ANGLES
from bulletnav.core.kinematics import TricycleParams
from bulletnav.core.teachers import ContextTeacher


@dataclass(frozen=True)
class TricycleTeacherConfig:
    max_range: float = 1.5  # [m] R_x of the laboratory robot (section 6)
    horizon: float = 0.7  # [m] arc length checked for contact
    check_step: float = 0.05  # [m] between footprint checks along an arc
    margin: float = 0.06  # [m] footprint inflation for the check
    aim_distance: float = 0.3  # [m] travel over which a steer's heading change meets the intent
    points_per_sector: int = 4  # obstacle points spread over each occupied sector's arc
    lookahead: float = 0.1  # [m] the context teacher's extra reach while it keeps a side
    params: TricycleParams = field(default_factory=TricycleParams)

    def __post_init__(self) -> None:
        for name in ("max_range", "horizon", "check_step", "aim_distance"):
            if not (math.isfinite(getattr(self, name)) and getattr(self, name) > 0):
                raise ValueError(f"TricycleTeacherConfig.{name} must be > 0: {getattr(self, name)}")
        if not (self.margin >= 0 and self.points_per_sector >= 2):
            raise ValueError("margin must be >= 0 and points_per_sector >= 2")


def sonar_points(ranges: np.ndarray, goal_bearing: float, sonar_offset: float,
                 per_sector: int) -> np.ndarray:
    """(N, 2) [m] robot-frame points (origin: rear axle midpoint) of every finite range."""
    r = np.asarray(ranges, float)
    s = np.flatnonzero(np.isfinite(r))
    frac = np.linspace(0.0, 1.0, per_sector)
    ang = goal_bearing + (s[:, None] + frac[None, :]) * SECTOR_WIDTH
    rr = np.repeat(r[s][:, None], per_sector, axis=1)
    return np.column_stack([sonar_offset + (rr * np.cos(ang)).ravel(), (rr * np.sin(ang)).ravel()])


def arc_poses(steers: np.ndarray, distances: np.ndarray, wheelbase: float) -> np.ndarray:
    """(S, D, 3) robot-frame poses x, y, theta after each distance on each steering arc."""
    kappa = np.tan(steers)[:, None] / wheelbase
    d = distances[None, :]
    theta = kappa * d
    safe = np.where(np.abs(kappa) < 1e-9, 1.0, kappa)
    x = np.where(np.abs(kappa) < 1e-9, d, np.sin(theta) / safe)
    y = np.where(np.abs(kappa) < 1e-9, 0.0, (1 - np.cos(theta)) / safe)
    return np.stack([x, y, theta], axis=-1)


def free_lengths(points: np.ndarray, cfg: TricycleTeacherConfig) -> np.ndarray:
    """(7,) [m] how far each steering arc goes before its footprint meets a point."""
    n = int(math.ceil(cfg.horizon / cfg.check_step))
    dist = np.linspace(cfg.check_step, cfg.horizon, n)
    if len(points) == 0:
        return np.full(len(STEER_ANGLES), cfg.horizon)
    p = cfg.params
    poses = arc_poses(STEER_ANGLES, dist, p.wheelbase)  # (S, D, 3)
    c, s = np.cos(poses[..., 2])[..., None], np.sin(poses[..., 2])[..., None]
    dx = points[None, None, :, 0] - poses[..., 0, None]
    dy = points[None, None, :, 1] - poses[..., 1, None]
    lx, ly = c * dx + s * dy - p.footprint_offset, -s * dx + c * dy
    hit = ((np.abs(lx) <= p.length / 2 + cfg.margin) & (np.abs(ly) <= p.width / 2 + cfg.margin)).any(-1)
    first = np.where(hit.any(1), hit.argmax(1), n)  # index of the first contact
    return np.concatenate([[0.0], dist])[first]


def steer_choice(intent: float, free: np.ndarray, cfg: TricycleTeacherConfig) -> int:
    """Steering unit following the intent [rad, robot frame] on a free arc (module docstring)."""
    turn = cfg.aim_distance * np.tan(STEER_ANGLES) / cfg.params.wheelbase
    miss = np.round(np.abs(wrap_angle(float(intent) - turn)), 9)
    j = np.arange(len(STEER_ANGLES))
    left_last = np.where(STEER_ANGLES > 0, 0, 1)
    ok = free >= cfg.horizon - 1e-9
    if ok.any():
        cand = j[ok]
        keys = (left_last[cand], np.abs(STEER_ANGLES[cand]), miss[cand])
    else:
        cand = j
        keys = (left_last, np.abs(STEER_ANGLES), miss, -np.round(free, 9))
    return int(cand[np.lexsort(keys)[0]])


class TricycleTeacher:
    """Section 6 teacher: a steering unit (0..6) from the 24 goal-frame ranges."""

    def __init__(self, config: TricycleTeacherConfig | None = None) -> None:
        self.config = config or TricycleTeacherConfig()
        self.context = ContextTeacher(self.config.max_range, self.config.lookahead)
        self.last_direction = 0  # the context teacher's output direction index
        self.last_free = np.zeros(len(STEER_ANGLES))

    def reset(self) -> None:
        self.context.reset()
        self.last_direction = 0

    def choose(self, ranges: np.ndarray, goal_distance: float, goal_bearing: float,
               turned: float = 0.0) -> int:
        """Steering unit for ranges (24, goal frame, from the sonar head) [m],
        goal distance [m], goal bearing relative to the heading [rad] and how
        far the goal direction turned since the last call [rad]."""
        assert len(ranges) == N_SECTORS
        cfg = self.config
        self.last_direction = self.context.choose(ranges, goal_distance, turned)
        intent = goal_bearing + self.last_direction * DIRECTION_STEP
        pts = sonar_points(ranges, goal_bearing, cfg.params.sonar_offset, cfg.points_per_sector)
        self.last_free = free_lengths(pts, cfg)
        return steer_choice(intent, self.last_free, cfg)
