"""Tricycle and point kinematics, checked against physics known by hand."""
import math

import numpy as np
import pytest

from bulletnav.core.geometry import Pose2
from bulletnav.core.robot.kinematics import (
    TricycleParams,
    arc_step,
    odometry_step,
    point_step,
    pursuit_steer,
    rear_wheel_speeds,
    sonar_xy,
    tricycle_step,
    turn_radius,
)

P = TricycleParams()


def test_params_are_the_papers_robot():
    assert (P.length, P.width) == (0.53, 0.46)
    assert P.max_steer == pytest.approx(math.radians(45))
    assert 10.0 <= P.mass_chassis + 2 * P.mass_rear_wheel + P.mass_front_wheel + P.mass_fork + P.mass_sonar <= 20.0
    assert P.min_turn_radius == pytest.approx(P.wheelbase)  # tan 45 = 1
    # the footprint covers the rear axle and the front wheel
    assert P.footprint_offset - P.length / 2 < -P.wheel_radius + 1e-9
    assert P.footprint_offset + P.length / 2 > P.wheelbase + P.wheel_radius - 1e-9


@pytest.mark.parametrize("field,value", [("length", 0.0), ("wheelbase", -1.0), ("max_steer", 2.0),
                                         ("track", 0.5), ("max_accel", math.nan)])
def test_params_reject_nonsense(field, value):
    with pytest.raises(ValueError, match=field):
        TricycleParams(**{field: value})


def test_straight_at_03_for_10_s_is_3_m():
    pose = Pose2(1.0, 2.0, math.radians(30))
    for _ in range(100):
        pose = tricycle_step(pose, 0.0, 0.3 * 0.1, P.wheelbase)
    assert math.hypot(pose.x - 1.0, pose.y - 2.0) == pytest.approx(3.0)
    assert pose.theta == pytest.approx(math.radians(30))


@pytest.mark.parametrize("steer_deg", [15.0, 30.0, 45.0, -30.0])
def test_arc_traces_radius_wheelbase_over_tan_steer(steer_deg):
    steer = math.radians(steer_deg)
    radius = P.wheelbase / math.tan(abs(steer))
    start = Pose2(0.0, 0.0, 0.7)
    # the centre of the turn lies on the left (steer > 0) of the heading
    side = math.copysign(1.0, steer)
    centre = (start.x - side * radius * math.sin(start.theta), start.y + side * radius * math.cos(start.theta))
    pose = start
    for _ in range(37):
        pose = tricycle_step(pose, steer, 0.05, P.wheelbase)
        assert math.hypot(pose.x - centre[0], pose.y - centre[1]) == pytest.approx(radius, abs=1e-9)
    # heading turned by distance / radius
    turned = (pose.theta - start.theta - side * 37 * 0.05 / radius + math.pi) % (2 * math.pi) - math.pi
    assert turned == pytest.approx(0.0, abs=1e-9)


def test_one_step_equals_many_steps():
    one = tricycle_step(Pose2(0, 0, 0), 0.4, 1.3, P.wheelbase)
    many = Pose2(0, 0, 0)
    for _ in range(13):
        many = tricycle_step(many, 0.4, 0.1, P.wheelbase)
    assert np.allclose(one, many, atol=1e-12)


def test_full_circle_returns_home():
    radius = turn_radius(math.radians(45), P.wheelbase)
    pose = arc_step(Pose2(3.0, 4.0, 1.0), 1 / radius, 2 * math.pi * radius)
    assert np.allclose(pose[:2], (3.0, 4.0), atol=1e-12)
    assert turn_radius(0.0, P.wheelbase) == math.inf


def test_outer_rear_wheel_runs_faster():
    left, right = rear_wheel_speeds(math.radians(30), 0.3, P)  # left turn: right wheel outside
    assert right > left > 0
    radius = P.wheelbase / math.tan(math.radians(30))
    assert right / left == pytest.approx((radius + P.track / 2) / (radius - P.track / 2))
    assert (left + right) / 2 * P.wheel_radius == pytest.approx(0.3)
    l0, r0 = rear_wheel_speeds(0.0, 0.3, P)
    assert l0 == r0 == pytest.approx(0.3 / P.wheel_radius)


def test_odometry_from_consistent_encoders_reproduces_the_arc():
    steer, distance = math.radians(20), 0.8
    left, right = rear_wheel_speeds(steer, 1.0, P)  # angles for 1 s at 1 m/s, scaled
    scale = distance / 1.0
    odo = odometry_step(Pose2(0, 0, 0), left * scale, right * scale, steer, P)
    assert np.allclose(odo, tricycle_step(Pose2(0, 0, 0), steer, distance, P.wheelbase), atol=1e-12)


def test_point_step_and_sonar_mount():
    assert np.allclose(point_step((1.0, 1.0), math.pi / 2, 0.06), (1.0, 1.06))
    assert np.allclose(sonar_xy(Pose2(1.0, 1.0, math.pi), P), (1.0 - P.sonar_offset, 1.0))


def test_pursuit_steer_is_the_arc_through_the_target():
    """Target (1, 1) from the origin facing +x: alpha 45 deg, chord sqrt 2, so the arc's
    curvature is 2 sin(45 deg) / sqrt(2) = 1 /m and the wheel angle atan(L * 1)."""
    limit = math.radians(45)
    assert pursuit_steer(Pose2(0, 0, 0), (1, 1), 0.4, limit, 1e-6) == pytest.approx(math.atan(0.4))
    assert pursuit_steer(Pose2(0, 0, 0), (2, 0), 0.4, limit, 1e-6) == 0.0
    assert pursuit_steer(Pose2(0, 0, 0), (-1, 0.1), 0.4, limit, 1e-6) == limit  # behind: full lock
    alpha = math.atan2(0.001, 0.01)  # a target 1 cm ahead: the chord floored at 0.3 m
    assert pursuit_steer(Pose2(0, 0, 0), (0.01, 0.001), 0.4, limit, 0.3) == pytest.approx(
        math.atan(0.4 * 2 * math.sin(alpha) / 0.3))
