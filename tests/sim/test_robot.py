"""The PyBullet tricycle: URDF as loaded, circles, drift, contacts, agreement with kinematics."""
import math
import shutil
import subprocess

import numpy as np
import pytest

from bulletnav.core.geometry import Pose2, Shapes2D
from bulletnav.core.interfaces import TricycleCommand
from bulletnav.core.robot.kinematics import TricycleParams
from bulletnav.core.robot.robots import KinematicTricycle
from bulletnav.core.world.model import Box, World
from bulletnav.errors import UserError
from bulletnav.resources import urdf_path
from bulletnav.sim.client import PhysicsSettings, connect
from bulletnav.sim.robot import BulletTricycle, SlipParams
from bulletnav.sim.robot_diag import circle_drive, straight_drive
from bulletnav.sim.robot_parts import joint_infos
from bulletnav.sim.scene import Scene

P = TricycleParams()


@pytest.fixture
def floor():
    client = connect()
    world = World("empty", (10.0, 10.0), boxes=(Box((8.0, 5.0), (0.4, 2.0, 0.5)),))
    yield client, Scene(client, world), world
    client.disconnect()


@pytest.mark.skipif(shutil.which("check_urdf") is None, reason="liburdfdom-tools not installed")
def test_check_urdf_passes_silently():
    done = subprocess.run(["check_urdf", str(urdf_path())], capture_output=True, text=True)
    assert done.returncode == 0 and done.stderr == ""


def test_yourdfpy_and_pybullet_see_the_same_joints_and_limits(floor):
    yourdfpy = pytest.importorskip("yourdfpy")
    model = yourdfpy.URDF.load(str(urdf_path()), load_meshes=False)
    robot = BulletTricycle(floor[0], floor[1])
    bullet = joint_infos(floor[0], robot.body)
    assert set(bullet) == {j.name for j in model.robot.joints}
    for joint in model.robot.joints:
        info = bullet[joint.name]
        assert info.type == {"revolute": 0, "continuous": 0, "fixed": 4}[joint.type]
        if joint.type == "revolute":
            assert (info.lower, info.upper) == pytest.approx((joint.limit.lower, joint.limit.upper))
            assert info.upper == pytest.approx(P.max_steer) and info.lower == pytest.approx(-P.max_steer)
        if joint.type == "continuous":  # PyBullet's way of saying "no limits"
            assert (info.lower, info.upper) == (0.0, -1.0)
        if joint.type != "fixed":
            assert info.max_force == pytest.approx(joint.limit.effort)
            assert np.allclose(info.axis, joint.axis)


def test_urdf_numbers_match_the_params():
    yourdfpy = pytest.importorskip("yourdfpy")
    model = yourdfpy.URDF.load(str(urdf_path()), load_meshes=False)
    joints = {j.name: j for j in model.robot.joints}
    assert joints["steering_joint"].origin[0, 3] == pytest.approx(P.wheelbase)
    left, right = joints["rear_left_wheel_joint"].origin, joints["rear_right_wheel_joint"].origin
    assert left[1, 3] - right[1, 3] == pytest.approx(P.track)
    assert joints["sonar_joint"].origin[0, 3] == pytest.approx(P.sonar_offset)
    assert joints["sonar_joint"].origin[2, 3] + P.wheel_radius == pytest.approx(P.sonar_height)
    links = {link.name: link for link in model.robot.links}
    deck = links["base_link"].collisions[0]
    assert np.allclose(deck.geometry.box.size[:2], (P.length, P.width))
    assert deck.origin[0, 3] == pytest.approx(P.footprint_offset)
    assert links["rear_left_wheel"].collisions[0].geometry.cylinder.radius == pytest.approx(P.wheel_radius)
    total = P.mass_chassis + 2 * P.mass_rear_wheel + P.mass_front_wheel + P.mass_fork + P.mass_sonar
    assert sum(link.inertial.mass for link in model.robot.links) == pytest.approx(total)
    assert joints["rear_left_wheel_joint"].limit.effort == pytest.approx(P.wheel_torque)
    assert joints["steering_joint"].limit.effort == pytest.approx(P.steer_torque)


def test_reset_places_the_rear_axle_midpoint(floor):
    robot = BulletTricycle(floor[0], floor[1])
    robot.reset(Pose2(2.0, 3.0, 2.5))
    assert np.allclose(robot.true_pose(), (2.0, 3.0, 2.5), atol=1e-6)
    assert robot.odom_pose() == Pose2(2.0, 3.0, 2.5)
    sonar = robot.sonar_position()
    assert np.allclose(sonar, (2.0 + P.sonar_offset * math.cos(2.5), 3.0 + P.sonar_offset * math.sin(2.5),
                               P.sonar_height), atol=3e-3)
    assert {"steer", "wheel_left", "wheel_right", "drift"} <= set(robot.state())


def test_contacts_count_objects_not_the_floor(floor):
    client, scene, _ = floor
    robot = BulletTricycle(client, scene)
    robot.reset(Pose2(6.0, 5.0, 0.0))  # front edge 6.465 m, box face at 7.8 m
    for _ in range(5):
        robot.apply(TricycleCommand(0.0, 0.3), 0.2)
    assert not robot.in_collision()
    for _ in range(25):
        robot.apply(TricycleCommand(0.0, 0.3), 0.2)
    assert robot.in_collision()
    robot.reset(Pose2(2.0, 2.0, 0.0))
    assert not robot.in_collision()


def test_bad_urdf_is_refused_before_pybullet(floor, tmp_path):
    two_roots = tmp_path / "two_roots.urdf"
    two_roots.write_text('<robot name="r"><link name="a"/><link name="b"/></robot>')
    with pytest.raises(UserError, match="two_roots.urdf: expected one root link"):
        BulletTricycle(floor[0], floor[1], urdf=two_roots)
    other = tmp_path / "arm.urdf"
    other.write_text('<robot name="r"><link name="a"/></robot>')
    with pytest.raises(UserError, match="arm.urdf.*lacks the joint"):
        BulletTricycle(floor[0], floor[1], urdf=other)


@pytest.mark.parametrize("steer_deg", [15.0, 30.0, 45.0])
@pytest.mark.parametrize("heading_deg", [0.0, 37.0, 135.0])
def test_slip_free_circle_has_the_kinematic_radius_at_any_heading(steer_deg, heading_deg):
    radius = P.wheelbase / math.tan(math.radians(steer_deg))
    lap = 2 * math.pi * radius / 0.5
    out = circle_drive(math.radians(steer_deg), 0.5, lap + 2.0, SlipParams.off(), math.radians(heading_deg))
    assert out["radius_measured"] == pytest.approx(radius, rel=0.05)
    assert out["radius_spread"] < 0.02 * radius  # a circle, not a polygon
    assert out["arc_fitted"] > 2 * math.pi * 0.9


def test_default_slip_drifts_like_the_lab_robot():
    out = straight_drive(0.3, 10.0)
    assert 0.05 <= out["final_drift"] <= 1.0
    assert out["distance_true"] < out["distance_odometry"]  # the loaded tyres roll short


def test_drift_does_not_depend_on_the_heading():
    drifts = [straight_drive(0.5, 4.0, heading=math.radians(h))["final_drift"] for h in (0.0, 45.0, 100.0)]
    assert max(drifts) - min(drifts) < 0.1 * max(drifts)


@pytest.mark.parametrize("steer_deg", [15.0, 45.0])
def test_kinematic_and_bullet_tricycle_agree_over_a_2m_arc(floor, steer_deg):
    client, scene, world = floor
    bullet = BulletTricycle(client, scene, slip=SlipParams.off())
    kinematic = KinematicTricycle(Shapes2D.from_world(world))
    for robot in (bullet, kinematic):
        robot.reset(Pose2(3.0, 3.0, 0.5))
    worst = 0.0
    for _ in range(int(round((2.0 / 0.3 + 0.3) / 0.2))):  # 2 m plus the speed ramp
        for robot in (bullet, kinematic):
            robot.apply(TricycleCommand(math.radians(steer_deg), 0.3), 0.2)
        a, b = bullet.true_pose(), kinematic.true_pose()
        worst = max(worst, math.hypot(a.x - b.x, a.y - b.y))
    assert worst < 0.05


def test_same_commands_same_trajectory():
    a = straight_drive(0.4, 1.0, heading=0.3)
    b = straight_drive(0.4, 1.0, heading=0.3)
    assert a == b


def test_steering_servo_follows_the_slew_limit_without_overshoot(floor):
    robot = BulletTricycle(floor[0], floor[1])
    robot.reset(Pose2(5.0, 5.0, 0.0))
    worst, peak = 0.0, 0.0
    for k in range(60):  # full left, then full right, at 1/30 s steps
        target = P.max_steer if k < 25 else -P.max_steer
        robot.apply(TricycleCommand(target, 0.3), 1 / 30)
        state = robot.state()
        worst = max(worst, abs(state["steer"] - state["steer_target"]))
        peak = max(peak, abs(state["steer"]))
    assert worst < math.radians(0.5)
    assert peak < P.max_steer + math.radians(0.1)


def _slalom_drift(heading_deg: float) -> float:
    client = connect()
    robot = BulletTricycle(client, Scene(client, World("floor", (40.0, 40.0))))
    robot.reset(Pose2(20.0, 20.0, math.radians(heading_deg)))
    for k in range(84):  # 5 m, swinging +-30 deg every 2 s
        robot.apply(TricycleCommand(math.radians(30) * (-1) ** (k // 10), 0.3), 0.2)
    drift = robot.state()["drift"]
    client.disconnect()
    return drift


def test_slalom_drift_does_not_depend_on_the_heading():
    a, b = _slalom_drift(0.0), _slalom_drift(45.0)
    assert 0.02 < a < 0.5 and abs(a - b) < 0.2 * max(a, b)


@pytest.mark.slow
@pytest.mark.parametrize("heading_deg", [0.0, 30.0, 60.0, 90.0, 135.0, 200.0])
def test_full_size_calibration_at_many_headings(heading_deg):
    """The issue's figures at the lab speed: 10 m straight, and circles of two laps."""
    heading = math.radians(heading_deg)
    drift = straight_drive(0.3, 10.0, heading=heading)["final_drift"]
    assert 0.05 <= drift <= 1.0
    for steer_deg in (15.0, 30.0, 45.0):
        radius = P.wheelbase / math.tan(math.radians(steer_deg))
        out = circle_drive(math.radians(steer_deg), 0.3, 4 * math.pi * radius / 0.3 + 2.0,
                           SlipParams.off(), heading)
        assert out["radius_measured"] == pytest.approx(radius, rel=0.05)
        assert out["radius_spread"] < 0.02 * radius


def test_wheels_roll_round_not_as_polygons(floor):
    """PyBullet's default hull for a URDF cylinder rolls like a polygon: the axle bobs
    and the encoders misread the distance. The implicit cylinders must not."""
    client, scene, _ = floor
    robot = BulletTricycle(client, scene, slip=SlipParams.off())
    robot.reset(Pose2(1.0, 1.0, 0.4))
    heights = []
    for k in range(90):  # 2 m at 0.3 m/s after the ramp, sampled every physics step
        robot.apply(TricycleCommand(0.0, 0.3), robot.physics_dt)
        if k > 30:
            heights.append(client.getBasePositionAndOrientation(robot.body)[0][2])
    assert max(heights) - min(heights) < 2e-4  # [m]
    assert robot.state()["drift"] < 0.005


def test_the_client_owns_the_physics_step(floor):
    """connect() applies PhysicsSettings once; the robot reads the step, changes nothing."""
    client, scene, _ = floor
    before = client.getPhysicsEngineParameters()
    robot = BulletTricycle(client, scene)
    assert client.getPhysicsEngineParameters() == before
    assert before["fixedTimeStep"] == robot.physics_dt == PhysicsSettings().time_step == 1.0 / 30.0
    assert before["numSolverIterations"] == PhysicsSettings().solver_iterations == 50
    with pytest.raises(ValueError, match="time step"):
        PhysicsSettings(time_step=0.1)
    with pytest.raises(ValueError, match="solver iterations"):
        PhysicsSettings(solver_iterations=0)
