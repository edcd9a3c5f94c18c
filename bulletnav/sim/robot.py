"""The laboratory tricycle in PyBullet: drive, encoders, odometry, contacts.

Reference point of true_pose() and odom_pose(): the midpoint of the rear
axle (the URDF's base_link frame), heading = chassis x axis; the footprint
sits TricycleParams.footprint_offset ahead of it (core/robot/kinematics.py).

Each control step of dt seconds runs dt / physics_dt physics steps. In each,
the steering servo (position control) follows a slew-limited target, the
commanded speed ramps at the acceleration limit, and each rear wheel's
velocity loop gets the speed its own circle needs at the *measured* steering
angle (the outer wheel faster), so a slip-free robot follows tricycle
kinematics. Odometry reads only what the real robot could: the rear wheel
encoder angles and the steering angle.

The physics step and solver belong to the client (sim/client.PhysicsSettings,
applied once by connect()); the robot reads the step back from it.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING, cast

from bulletnav.core.geometry import Pose2
from bulletnav.core.interfaces import TricycleCommand
from bulletnav.core.robot.kinematics import TricycleParams, odometry_step, rear_wheel_speeds
from bulletnav.core.world.model import Box, Cylinder, Mesh
from bulletnav.errors import UserError
from bulletnav.sim.client import Quaternion, Vec3, pybullet_module, time_step
from bulletnav.sim.robot_parts import (
    JOINT_NAMES,
    JointInfo,
    JointState,
    SlipParams,
    apply_slip,
    joint_infos,
    load_tricycle,
)

if TYPE_CHECKING:
    from pathlib import Path

    from pybullet_utils.bullet_client import BulletClient

    from bulletnav.sim.scene import Scene

__all__ = ["BulletTricycle", "SlipParams", "JointInfo"]

# Steering servo gains (PyBullet's PD on the joint, per physics step): stiff
# enough to follow a 120 deg/s slew without lag, yet stable at the 1/30 s step
# of sim/client.PhysicsSettings.
STEER_POSITION_GAIN = 0.6
STEER_VELOCITY_GAIN = 1.0
_SPAWN_LIFT = 0.0  # [m] start touching: a drop of even 2 mm sinks 9 mm into the floor in one 1/30 s step


class BulletTricycle:
    """Robot protocol implementation on a PyBullet client holding `scene`."""
    kind = "tricycle"

    def __init__(self, client: BulletClient, scene: Scene, params: TricycleParams | None = None,
                 slip: SlipParams = SlipParams(), urdf: str | Path | None = None) -> None:
        # the dimensions of the URDF that is loaded, unless the caller has its own
        params = params or TricycleParams.from_urdf(urdf)
        self.client, self.scene, self.params, self.slip = client, scene, params, slip
        self.physics_dt = time_step(client)  # [s] the client's, set once by connect()
        pb = pybullet_module()
        self._POSITION_CONTROL, self._VELOCITY_CONTROL = pb.POSITION_CONTROL, pb.VELOCITY_CONTROL
        self.body = load_tricycle(client, urdf, [0, 0, params.wheel_radius + _SPAWN_LIFT], [0, 0, 0, 1],
                                  rolling_radius_loss=slip.rolling_radius_loss)
        self._find_joints(urdf)
        self._inertial: tuple[Vec3, Quaternion] = client.getDynamicsInfo(self.body, -1)[3:5]  # COM pose in base frame
        self._obstacles = set(scene.obstacle_ids)
        apply_slip(client, self.body, scene.ground, self.joints, slip)
        # the front wheel rolls freely: switch off PyBullet's default velocity motor
        client.setJointMotorControl2(self.body, self._front, self._VELOCITY_CONTROL, force=0)
        self.reset(Pose2(0.0, 0.0, 0.0))

    def _find_joints(self, urdf: str | Path | None) -> None:
        self.joints = joint_infos(self.client, self.body)
        missing = [n for n in JOINT_NAMES if n not in self.joints]
        if missing:
            raise UserError(f"{urdf}: URDF lacks the joint(s) {', '.join(missing)}")
        self._left, self._right, self._steer_j, self._front = (
            self.joints[n].joint_index for n in JOINT_NAMES[:4])
        self._sonar_link = self.joints["sonar_joint"].joint_index  # PyBullet: child link index = joint index

    # ---- Robot protocol --------------------------------------------------

    def reset(self, pose: Pose2) -> None:
        c = self.client
        pose = Pose2(*map(float, pose))
        pos, orn = self._com_pose(pose)
        c.resetBasePositionAndOrientation(self.body, pos, orn)
        c.resetBaseVelocity(self.body, [0, 0, 0], [0, 0, 0])
        for info in self.joints.values():
            if info.name != "sonar_joint":
                c.resetJointState(self.body, info.joint_index, 0.0, 0.0)
        self._steer_target = self._speed = 0.0
        self._touched: int | None = None
        self._drive = [0.0, 0.0]  # [rad] the wheel turns the velocity loops were asked for since reset
        self._encoders = self._read_encoders()
        self._odom = pose
        self._collided = False
        self._steer_sent: tuple[float, float] | None = None
        self._set_steering(0.0)
        self._set_wheels(0.0, 0.0)

    def apply(self, command: TricycleCommand, dt: float) -> None:
        """Drive for dt [s] (a whole number of physics steps, at least one)."""
        if not (math.isfinite(dt) and dt > 0):
            raise ValueError(f"dt must be finite and > 0, got {dt}")
        p = self.params
        steer_cmd = max(-p.max_steer, min(p.max_steer, float(command.steer)))
        speed_cmd = max(-p.max_speed, min(p.max_speed, float(command.speed)))
        h = self.physics_dt
        for _ in range(max(1, round(dt / h))):
            change = max(-p.steer_rate * h, min(p.steer_rate * h, steer_cmd - self._steer_target))
            self._steer_target += change
            self._speed += max(-p.max_accel * h, min(p.max_accel * h, speed_cmd - self._speed))
            # PyBullet's servo ends the step at target + rate * h: give it the step's start
            self._set_steering(self._steer_target - change, change / h)
            # the wheels follow the measured steering, plus half the slew this step will add
            left, right = rear_wheel_speeds(self._encoders[2] + change / 2, self._speed, p)
            self._set_wheels(left, right)
            self._drive[0] += left * h
            self._drive[1] += right * h
            self.client.stepSimulation()
            self._update_odometry()
            self._collided = self._collided or self._touching_obstacle()

    def true_pose(self) -> Pose2:
        """Rear axle midpoint and chassis heading, from PyBullet's base (COM) pose."""
        c = self.client
        com_pos, com_orn = c.getBasePositionAndOrientation(self.body)
        inv_pos, inv_orn = c.invertTransform(*self._inertial)
        pos, orn = c.multiplyTransforms(com_pos, com_orn, inv_pos, inv_orn)
        return Pose2(pos[0], pos[1], c.getEulerFromQuaternion(orn)[2])

    def odom_pose(self) -> Pose2:
        return self._odom

    def in_collision(self) -> bool:
        """Has the robot touched an object or wall (not the floor) since reset?"""
        return self._collided

    def sonar_position(self) -> tuple[float, float, float]:
        state = self.client.getLinkState(self.body, self._sonar_link, computeForwardKinematics=True)
        return tuple(state[4])  # worldLinkFramePosition: the transducer head

    def state(self) -> dict[str, float]:
        """Steering [rad], speeds [m/s, rad/s], drift [m]; and per rear wheel the turn its
        velocity loop was commanded (drive_*) and the turn its encoder measured (encoder_*)
        since reset [rad], from which a recording shows the wheel's slip."""
        states = [JointState(*s) for s in self.client.getJointStates(
            self.body, [self._left, self._right, self._steer_j])]
        true, odom = self.true_pose(), self._odom
        return {"steer": states[2].position, "steer_target": self._steer_target,
                "speed": self._speed, "wheel_left": states[0].velocity,
                "wheel_right": states[1].velocity,
                "drift": math.hypot(true.x - odom.x, true.y - odom.y),
                "drive_left": self._drive[0], "drive_right": self._drive[1],
                "encoder_left": states[0].position, "encoder_right": states[1].position}

    # ---- internals -------------------------------------------------------

    def _com_pose(self, pose: Pose2) -> tuple[Vec3, Quaternion]:
        """PyBullet places the base by its centre of mass: convert from our reference point."""
        c = self.client
        orn = c.getQuaternionFromEuler([0, 0, pose.theta])
        z = self.params.wheel_radius + _SPAWN_LIFT
        return cast("tuple[Vec3, Quaternion]", c.multiplyTransforms([pose.x, pose.y, z], orn, *self._inertial))

    def _read_encoders(self) -> tuple[float, float, float]:
        """(left angle, right angle, steering angle) [rad]."""
        s = self.client.getJointStates(self.body, [self._left, self._right, self._steer_j])
        return (s[0][0], s[1][0], s[2][0])

    def _update_odometry(self) -> None:
        old, new = self._encoders, self._read_encoders()
        steer = (old[2] + new[2]) / 2  # the steering angle over the step, as the robot samples it
        self._odom = odometry_step(self._odom, new[0] - old[0], new[1] - old[1], steer, self.params)
        self._encoders = new

    def _touching_obstacle(self) -> bool:
        for pt in self.client.getContactPoints(bodyA=self.body):
            if pt[2] in self._obstacles:
                self._touched = pt[2]  # the body of the first contact
                return True
        return False

    def touched(self) -> Box | Cylinder | Mesh | None:
        """The world object (Box, Cylinder, Mesh) of the first contact since reset, None if none."""
        return self.scene.object_of.get(self._touched) if self._touched is not None else None

    def _set_steering(self, angle: float, rate: float = 0.0) -> None:
        """Servo to `angle` [rad], feeding forward the target's slew `rate` [rad/s]."""
        if (angle, rate) == self._steer_sent:
            return  # PyBullet keeps the last motor setting; a call per physics step costs
        self._steer_sent = (angle, rate)
        self.client.setJointMotorControl2(self.body, self._steer_j, self._POSITION_CONTROL,
                                          targetPosition=angle, targetVelocity=rate,
                                          force=self.params.steer_torque,
                                          positionGain=STEER_POSITION_GAIN,
                                          velocityGain=STEER_VELOCITY_GAIN)

    def _set_wheels(self, left: float, right: float) -> None:
        torque = self.params.wheel_torque
        self.client.setJointMotorControlArray(self.body, [self._left, self._right], self._VELOCITY_CONTROL,
                                              targetVelocities=[left, right], forces=[torque, torque])
