"""The tricycle's seven steering arcs: each steering angle held over a short horizon.

One owner for the privileged expert (learning/expert.py, on the true map) and the
safety shield (core/mapping/shield.py, on the sonar map the robot believes): both
hold each of the net's 7 steering angles (core/interfaces.STEER_ANGLES) on the exact
arc of the rear axle (curvature tan(steer) / wheelbase, core/robot/kinematics),
sampled every control step (0.06 m), and read the footprint there.
"""
from __future__ import annotations

import math

import numpy as np

from bulletnav.core.arrays import FloatArray
from bulletnav.core.geometry import Pose2
from bulletnav.core.interfaces import STEER_ANGLES
from bulletnav.core.params import CONTROL_DT, TRICYCLE_SPEED
from bulletnav.core.robot.kinematics import TricycleParams


def arc_frames(pose: Pose2, body: TricycleParams, lookahead: float,
               steers: FloatArray = STEER_ANGLES) -> tuple[FloatArray, FloatArray]:
    """Footprint centre (m, n, 2) [m] and heading (m, n) [rad] along each steering angle's
    arc (default the net's 7), sampled every control step out to `lookahead` [m] (the
    first sample one step on)."""
    step = TRICYCLE_SPEED * CONTROL_DT
    d = np.arange(1, max(1, round(lookahead / step)) + 1) * step  # (n,)
    k = np.tan(np.asarray(steers, float))[:, None] / body.wheelbase  # (m, 1)
    th = pose.theta + k * d
    straight = np.abs(k) < 1e-9
    ks = np.where(straight, 1.0, k)
    x = pose.x + np.where(straight, d * math.cos(pose.theta), (np.sin(th) - math.sin(pose.theta)) / ks)
    y = pose.y + np.where(straight, d * math.sin(pose.theta), (math.cos(pose.theta) - np.cos(th)) / ks)
    heading = np.stack([np.cos(th), np.sin(th)], axis=-1)
    centre: FloatArray = np.stack([x, y], axis=-1) + body.footprint_offset * heading
    return centre, np.asarray(th, float)


def arc_points(pose: Pose2, body: TricycleParams, lookahead: float) -> tuple[FloatArray, FloatArray]:
    """Footprint centre and front-edge centre (7, n, 2) [m] along each steering
    angle's arc, sampled every control step out to `lookahead`."""
    centre, th = arc_frames(pose, body, lookahead)
    front: FloatArray = centre + body.length / 2 * np.stack([np.cos(th), np.sin(th)], axis=-1)
    return centre, front
