"""Calibration drives of the PyBullet tricycle on an empty floor.

circle_drive: hold a steering angle and speed; fit a circle to the true
path once the steering and speed ramps are over. straight_drive: drive until
odometry believes it has covered the distance, as a user would when checking
dead reckoning with a tape measure.
"""
from __future__ import annotations

import math

import numpy as np

from bulletnav.core.geometry import Pose2
from bulletnav.core.interfaces import TricycleCommand
from bulletnav.core.kinematics import TricycleParams, fit_circle
from bulletnav.core.world import World
from bulletnav.sim.client import connect
from bulletnav.sim.robot import BulletTricycle
from bulletnav.sim.robot_parts import SlipParams
from bulletnav.sim.scene import Scene

CONTROL_DT = 0.2  # [s] control step of the drives (the episodes' step)
SETTLE = 0.4  # [s] after the ramps, before the circle fit starts


def _robot(slip: SlipParams, params: TricycleParams, heading: float):
    client = connect()
    scene = Scene(client, World("empty-floor", (100.0, 100.0)))
    robot = BulletTricycle(client, scene, params=params, slip=slip)
    robot.reset(Pose2(50.0, 50.0, heading))
    return client, robot


def circle_drive(steer: float, speed: float, seconds: float, slip: SlipParams = SlipParams(),
                 heading: float = 0.0, params: TricycleParams = TricycleParams()) -> dict:
    """Drive at steering angle steer [rad] and speed [m/s] for seconds [s]; measure the circle."""
    if not 0 < abs(steer) <= params.max_steer + 1e-12:
        raise ValueError(f"steer must be non-zero and within +-{math.degrees(params.max_steer)} deg")
    ramp = max(abs(steer) / params.steer_rate, speed / params.max_accel) + SETTLE
    client, robot = _robot(slip, params, heading)
    try:
        poses = []
        for k in range(int(round(seconds / CONTROL_DT))):
            robot.apply(TricycleCommand(steer, speed), CONTROL_DT)
            if (k + 1) * CONTROL_DT >= ramp:
                poses.append(robot.true_pose())
        drift = robot.state()["drift"]
    finally:
        client.disconnect()
    xy = np.array([p[:2] for p in poses]).reshape(-1, 2)
    arc = speed * len(xy) * CONTROL_DT / (params.wheelbase / math.tan(abs(steer)))
    if len(xy) < 5 or arc < 1.0:
        raise ValueError(f"{seconds} s leave too little of a circle after the {ramp:.1f} s ramp "
                         "(need about 1 rad of arc)")
    centre, radius = fit_circle(xy)
    dist = np.hypot(xy[:, 0] - centre[0], xy[:, 1] - centre[1])
    return {"radius_measured": radius,
            "radius_kinematic": params.wheelbase / math.tan(abs(steer)),
            "radius_spread": float(dist.max() - dist.min()),
            "final_drift": drift, "arc_fitted": arc, "points_fitted": len(xy)}


def straight_drive(speed: float, distance: float, slip: SlipParams = SlipParams(),
                   heading: float = 0.0, params: TricycleParams = TricycleParams()) -> dict:
    """Drive straight until odometry reads `distance` [m]; compare with the truth."""
    client, robot = _robot(slip, params, heading)
    try:
        start = robot.true_pose()
        steps, limit = 0, int(math.ceil((distance / speed + speed / params.max_accel) / CONTROL_DT)) + 50
        while _travelled(start, robot.odom_pose()) < distance and steps < limit:
            robot.apply(TricycleCommand(0.0, speed), CONTROL_DT)
            steps += 1
        true, odom = robot.true_pose(), robot.odom_pose()
    finally:
        client.disconnect()
    dx, dy = true.x - start.x, true.y - start.y
    return {"distance_true": math.hypot(dx, dy), "distance_odometry": _travelled(start, odom),
            "final_drift": math.hypot(true.x - odom.x, true.y - odom.y),
            # across the commanded line, + = left of it
            "lateral_error": -dx * math.sin(start.theta) + dy * math.cos(start.theta),
            "heading_error_deg": math.degrees((true.theta - start.theta + math.pi) % (2 * math.pi) - math.pi),
            "seconds": steps * CONTROL_DT}


def _travelled(start: Pose2, pose: Pose2) -> float:
    return math.hypot(pose.x - start.x, pose.y - start.y)
