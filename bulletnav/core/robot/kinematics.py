"""Tricycle and point-robot kinematics: exact arc steps, wheel speeds, odometry.

The tricycle's Pose2 is the midpoint of the rear axle (x, y) and the heading
of the chassis. With front steering angle delta and wheelbase L, the rear
axle midpoint moves on a circle of radius L / tan(delta) (infinite when
delta = 0), counter-clockwise for delta > 0. The footprint rectangle
(length x width) is centred `footprint_offset` ahead of the reference point.

Pure numpy + math; every layer (teachers, episodes, the PyBullet robot, the
recorder) takes its dimensions from TricycleParams so they agree, and
TricycleParams takes them from the robot's URDF (core/robot/urdf_model.py).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, fields
from pathlib import Path

import numpy as np
import numpy.typing as npt

from bulletnav.core.geometry import Pose2, wrap_angle
from bulletnav.core.robot.urdf_model import tricycle_values

_STRAIGHT = 1e-9  # [1/m] curvature below which an arc is a straight line
STRAIGHT_CURVATURE = _STRAIGHT  # the public name (core/batch/motion.py follows the same rule)


class _FromUrdf(float):
    """The default of a TricycleParams field that the robot's URDF fixes (a NaN, told apart
    from a NaN passed on purpose by identity)."""

    def __repr__(self) -> str:
        return "FROM_URDF"


FROM_URDF: float = _FromUrdf("nan")


@dataclass(frozen=True)
class TricycleParams:
    """The laboratory robot of section 6.

    Every FROM_URDF field is read from the robot's URDF (core/robot/urdf_model.py):
    TricycleParams() takes them from the shipped urdf/tricycle.urdf,
    TricycleParams.from_urdf(path) from another robot's file, and a field given
    by name overrides the file. Only the drive limits max_accel and max_speed,
    which a URDF does not describe, are numbers here.
    """
    length: float = FROM_URDF  # [m] footprint along the heading (base_link collision box)
    width: float = FROM_URDF  # [m] footprint across the heading
    wheelbase: float = FROM_URDF  # [m] rear axle to the front wheel's steering axis
    track: float = FROM_URDF  # [m] between the rear wheel centres
    wheel_radius: float = FROM_URDF  # [m] of the rear wheels (their collision cylinders)
    footprint_offset: float = FROM_URDF  # [m] footprint centre ahead of the rear axle midpoint
    sonar_offset: float = FROM_URDF  # [m] sonar head ahead of the rear axle midpoint
    sonar_height: float = FROM_URDF  # [m] sonar head above the floor
    max_steer: float = FROM_URDF  # [rad] |steering angle| limit (steering joint limits)
    steer_rate: float = FROM_URDF  # [rad/s] steering servo slew limit (steering joint velocity)
    max_accel: float = 0.5  # [m/s^2] |d speed / dt| limit
    max_speed: float = 0.6  # [m/s] |speed| limit
    wheel_torque: float = FROM_URDF  # [N m] each rear motor's torque limit (URDF effort)
    steer_torque: float = FROM_URDF  # [N m] steering servo's torque limit (URDF effort)
    mass_chassis: float = FROM_URDF  # [kg] deck with battery
    mass_rear_wheel: float = FROM_URDF  # [kg] each, with its motor's rotor
    mass_front_wheel: float = FROM_URDF  # [kg]
    mass_fork: float = FROM_URDF  # [kg] steering fork
    mass_sonar: float = FROM_URDF  # [kg] mast and transducer

    def __post_init__(self) -> None:
        unset = [f.name for f in fields(self) if getattr(self, f.name) is FROM_URDF]
        if unset:
            shipped = tricycle_values()
            for name in unset:
                object.__setattr__(self, name, shipped[name])
        positive = ("length", "width", "wheelbase", "track", "wheel_radius", "sonar_height",
                    "max_steer", "steer_rate", "max_accel", "max_speed", "wheel_torque",
                    "steer_torque", "mass_chassis",
                    "mass_rear_wheel", "mass_front_wheel", "mass_fork", "mass_sonar")
        for name in positive:
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"TricycleParams.{name} must be finite and > 0, got {value}")
        if self.max_steer >= math.pi / 2:
            raise ValueError(f"TricycleParams.max_steer must be < 90 deg, got {self.max_steer}")
        if self.track >= self.width:
            raise ValueError("TricycleParams.track must be narrower than the width")

    @classmethod
    def from_urdf(cls, path: str | Path | None = None, **overrides: float) -> TricycleParams:
        """The robot of a URDF file (None: the shipped one); UserError (one line) if the file
        is bad, ValueError if its numbers make no tricycle."""
        return cls(**{**tricycle_values(path), **overrides})

    @property
    def min_turn_radius(self) -> float:  # [m] of the rear axle midpoint at max_steer
        return self.wheelbase / math.tan(self.max_steer)


def curvature(steer: float, wheelbase: float) -> float:
    """Path curvature [1/m] of the rear axle midpoint (+ = counter-clockwise)."""
    return math.tan(steer) / wheelbase


def turn_radius(steer: float, wheelbase: float) -> float:
    """Signed turning radius [m] (inf when straight)."""
    k = curvature(steer, wheelbase)
    return math.inf if abs(k) < _STRAIGHT else 1.0 / k


def pursuit_steer(pose: Pose2, target: npt.ArrayLike, wheelbase: float, max_steer: float,
                  min_chord: float) -> float:
    """Pure pursuit's front-wheel angle [rad] towards target (x, y) [m]: the arc through it
    tangent to the heading, atan(L 2 sin(alpha) / d), d at least min_chord [m]; a target
    behind the robot turns it at full lock; always within +-max_steer."""
    tx, ty = (float(v) for v in np.asarray(target, float)[:2])
    dx, dy = tx - pose.x, ty - pose.y
    distance = math.hypot(dx, dy)
    if distance < 1e-9:
        return 0.0
    alpha = float(wrap_angle(math.atan2(dy, dx) - pose.theta))
    if abs(alpha) > math.pi / 2:
        return math.copysign(max_steer, alpha)
    kappa = 2.0 * math.sin(alpha) / max(distance, min_chord)
    return float(np.clip(math.atan(wheelbase * kappa), -max_steer, max_steer))


def arc_step(pose: Pose2, kappa: float, distance: float) -> Pose2:
    """Move `distance` [m] along a path of constant curvature kappa [1/m], exactly."""
    x, y, th = pose
    dth = kappa * distance
    if abs(kappa) < _STRAIGHT:
        return Pose2(x + distance * math.cos(th), y + distance * math.sin(th), th)
    # chord of the arc: length 2 sin(dth/2)/kappa in the mean direction th + dth/2
    chord = 2.0 * math.sin(dth / 2) / kappa
    mid = th + dth / 2
    return Pose2(x + chord * math.cos(mid), y + chord * math.sin(mid), wrap_angle(th + dth))


def tricycle_step(pose: Pose2, steer: float, distance: float, wheelbase: float) -> Pose2:
    """Exact pose after the rear axle midpoint travels `distance` [m] at steering angle steer [rad]."""
    return arc_step(pose, curvature(steer, wheelbase), distance)


def rear_wheel_speeds(steer: float, speed: float, params: TricycleParams) -> tuple[float, float]:
    """(left, right) rear wheel angular speeds [rad/s] for a turn at `speed` [m/s] of the
    axle midpoint: each wheel runs on its own circle, the outer one faster."""
    half = curvature(steer, params.wheelbase) * params.track / 2
    return (speed * (1 - half) / params.wheel_radius,
            speed * (1 + half) / params.wheel_radius)


def odometry_step(pose: Pose2, d_left: float, d_right: float, steer: float,
                  params: TricycleParams) -> Pose2:
    """Dead reckoning from rear encoder increments [rad] and the measured steering angle [rad].

    Distance is the mean rolled distance of the two rear wheels; the heading
    change comes from the steering angle (tricycle kinematics), as on a robot
    whose encoders assume the wheels do not slip.
    """
    distance = params.wheel_radius * (d_left + d_right) / 2
    return tricycle_step(pose, steer, distance, params.wheelbase)


def point_step(xy: tuple[float, float], direction: float, step: float) -> tuple[float, float]:
    """The point robot's move: `step` [m] in world direction `direction` [rad]."""
    return (xy[0] + step * math.cos(direction), xy[1] + step * math.sin(direction))


def ahead_xy(pose: Pose2, offset: float) -> tuple[float, float]:
    """World position [m] of the point `offset` [m] ahead of a pose along its heading
    (the sonar head, the footprint centre)."""
    return (pose.x + offset * math.cos(pose.theta), pose.y + offset * math.sin(pose.theta))


def sonar_xy(pose: Pose2, params: TricycleParams) -> tuple[float, float]:
    """World position [m] of the sonar head for a tricycle pose."""
    return ahead_xy(pose, params.sonar_offset)


def fit_circle(points: npt.ArrayLike) -> tuple[tuple[float, float], float]:
    """Least-squares circle through points (N, 2): (centre, radius) [m] (Kasa's algebraic fit)."""
    xy = np.asarray(points, float).reshape(-1, 2)
    if len(xy) < 3:
        raise ValueError("a circle fit needs at least 3 points")
    a = np.column_stack([2 * xy, np.ones(len(xy))])
    (cx, cy, c), *_ = np.linalg.lstsq(a, (xy ** 2).sum(axis=1), rcond=None)
    return (float(cx), float(cy)), float(math.sqrt(c + cx * cx + cy * cy))
