"""Pieces of the PyBullet tricycle: joint info by name, the slip model, loading.

What makes dead reckoning drift, and how it is modelled here:
- Coulomb friction at each wheel-floor contact (Bullet multiplies the two
  bodies' coefficients), a rolling-friction torque (lever arm [m] times the
  normal force, times the floor's coefficient) and a spinning-friction torque
  about the contact normal. At 0.1-0.6 m/s on a flat floor they make the
  wheels slide only a little (in turns and while the steering moves).
- Tyre deflection: a loaded rubber tyre rolls on an effective radius about a
  third of its static deflection smaller than its nominal radius, so each
  wheel turn carries the robot less far than the encoders assume. This
  free-rolling longitudinal slip is what dominates on a straight run.
A mismatch between the two rear motors would be the other classic cause, but
PyBullet resolves such a fight between over-constrained wheels along its
world-axis friction directions, so the drift then depends on the heading (an
artefact); the rear wheels are therefore driven at the consistent speeds.
SlipParams() gives the paper's drift (a few cm to a few dm over 5-10 m);
SlipParams.off() the ideal robot.
"""
from __future__ import annotations

import contextlib
import ctypes
import math
import os
import re
import sys
import tempfile
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, NamedTuple, cast

from bulletnav.core.robot.urdf_check import check_urdf
from bulletnav.core.robot.urdf_model import REAR_JOINTS, TRICYCLE_JOINTS
from bulletnav.errors import UserError, printable
from bulletnav.resources import urdf_path
from bulletnav.sim.client import pybullet_module

if TYPE_CHECKING:
    from collections.abc import Iterator, Sequence

    from pybullet_utils.bullet_client import BulletClient

JOINT_NAMES = TRICYCLE_JOINTS  # the five joints every tricycle URDF names (core/robot/urdf_model.py)
WHEEL_JOINTS = ("rear_left_wheel_joint", "rear_right_wheel_joint", "front_wheel_joint")
SONAR_LINK = "sonar_mount"
_B3_HEADER = re.compile(r"b3(?:Warning|Error|Printf)\[[^\]]*\]:")


class JointInfo(NamedTuple):
    """PyBullet's getJointInfo tuple, named."""
    joint_index: int
    name: str
    type: int
    q_index: int
    u_index: int
    flags: int
    damping: float
    friction: float
    lower: float  # [rad] or [m]; continuous joints report lower=0, upper=-1
    upper: float
    max_force: float
    max_velocity: float
    link_name: str
    axis: tuple[float, float, float]
    parent_frame_pos: tuple[float, float, float]
    parent_frame_orn: tuple[float, float, float, float]
    parent_index: int


class JointState(NamedTuple):
    """PyBullet's getJointState tuple, named."""
    position: float  # [rad]
    velocity: float  # [rad/s]
    reaction_forces: tuple[float, float, float, float, float, float]
    applied_torque: float  # [N m]


def joint_infos(client: BulletClient, body: int) -> dict[str, JointInfo]:
    """Every joint of a body by name (names decoded from bytes)."""
    infos: dict[str, JointInfo] = {}
    for i in range(client.getNumJoints(body)):
        raw = list(client.getJointInfo(body, i))
        raw[1], raw[12] = raw[1].decode(), raw[12].decode()
        infos[raw[1]] = JointInfo(*raw)
    return infos


@dataclass(frozen=True)
class SlipParams:
    """Friction of wheels and floor, and the tyres' deflection (see module doc).

    Bullet combines a contact's coefficients as: Coulomb mu = wheel * floor;
    rolling = wheel.rolling * floor mu (the floor has none of its own);
    spinning likewise. Defaults: rubber on a vinyl lab floor (mu 0.8), a
    rolling-resistance coefficient of about 1.3 % of the 0.06 m radius, a
    contact patch of about 1 cm, and a 2 mm static tyre deflection, which
    makes the tyres roll 0.67 mm (1.1 %) short of their nominal radius.
    `bulletnav robot straight` measures the drift they give (figures:
    docs/decisions.md).
    """
    wheel_friction: float = 1.0  # [-] tyre Coulomb friction
    floor_friction: float = 0.8  # [-] floor Coulomb friction (replaces scene.GROUND_FRICTION)
    rolling_friction: float = 0.001  # [m] tyre rolling-resistance lever arm
    spinning_friction: float = 0.005  # [m] torsional friction of the contact patch
    tyre_deflection: float = 0.002  # [m] static deflection of the loaded rear tyres (~45 N each)

    def __post_init__(self) -> None:
        for name in ("wheel_friction", "floor_friction"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"SlipParams.{name} must be finite and > 0, got {value}")
        for name in ("rolling_friction", "spinning_friction", "tyre_deflection"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0):
                raise ValueError(f"SlipParams.{name} must be finite and >= 0, got {value}")
        if self.tyre_deflection > 0.02:
            raise ValueError(f"SlipParams.tyre_deflection must be <= 0.02 m, got {self.tyre_deflection}")

    @property
    def rolling_radius_loss(self) -> float:  # [m] nominal minus effective rolling radius
        return self.tyre_deflection / 3.0

    @staticmethod
    def off() -> SlipParams:
        """Grip without loss: high friction, no rolling or spinning losses, rigid tyres."""
        return SlipParams(wheel_friction=1.5, floor_friction=1.0, rolling_friction=0.0,
                          spinning_friction=0.0, tyre_deflection=0.0)


def load_tricycle(client: BulletClient, urdf: str | Path | None, base_pos: Sequence[float], base_orn: Sequence[float],
                  rolling_radius_loss: float = 0.0) -> int:
    """Validate the URDF as XML, then load it with round wheels and the file's inertias.

    With rolling_radius_loss > 0 the rear wheels' collision cylinders are made
    that much smaller (their loaded rolling radius) in a temporary copy.
    """
    path = check_urdf(urdf if urdf is not None else urdf_path("tricycle.urdf"), JOINT_NAMES)
    p = pybullet_module()
    # implicit cylinders keep the wheels round (PyBullet's default is a polygonal hull,
    # which rolls as a polygon); URDF inertias are the robot's, not the collision boxes'.
    flags = p.URDF_USE_IMPLICIT_CYLINDER | p.URDF_USE_INERTIA_FROM_FILE
    with tempfile.TemporaryDirectory(prefix="bulletnav-urdf-") as tmp:
        load_path = path
        if rolling_radius_loss > 0:
            load_path = Path(tmp) / path.name
            load_path.write_text(_loaded_tyres(path, rolling_radius_loss), encoding="utf-8")
        return _load_urdf(client, path, load_path, base_pos, base_orn, flags)


def _load_urdf(client: BulletClient, path: Path, load_path: Path, base_pos: Sequence[float],
               base_orn: Sequence[float], flags: int) -> int:
    """loadURDF with PyBullet's b3Warning/b3Error lines (written from C to fd 1) caught:
    they never reach stdout; on failure they make the one-line error, else go to stderr."""
    p = pybullet_module()
    body, failure = None, None
    with tempfile.TemporaryFile() as log:
        with _fd1_to(log.fileno()):
            try:
                body = client.loadURDF(str(load_path), base_pos, base_orn, flags=flags)
            except p.error as err:
                failure = err
        log.seek(0)
        said = log.read().decode("utf-8", "replace")
    if failure is not None or body is None:
        raise UserError(f"{path}: PyBullet cannot load the URDF: {_complaint(said) or failure}")
    if "mesh" in said.lower():  # a backstop: urdf_meshes.py refuses what PyBullet would drop
        client.removeBody(body)
        raise UserError(f"{path}: PyBullet dropped a mesh: {_complaint(said)}")
    sys.stderr.write("".join(printable(line) + "\n" for line in said.splitlines()))  # it may quote the file
    return int(body)


def _complaint(said: str) -> str:
    """PyBullet's messages on one line, without their b3Warning[file,line]: headers."""
    lines = _B3_HEADER.sub("\n", said).splitlines()
    return "; ".join(line.strip() for line in lines if line.strip())[:300]


@contextlib.contextmanager
def _fd1_to(fd: int) -> Iterator[None]:
    """Point fd 1 at `fd` (C's buffered stdout is flushed before it is pointed back)."""
    sys.stdout.flush()
    saved = os.dup(1)
    os.dup2(fd, 1)
    try:
        yield
    finally:
        ctypes.CDLL(None).fflush(None)
        os.dup2(saved, 1)
        os.close(saved)


def _loaded_tyres(path: Path, loss: float) -> str:
    """URDF text with the rear wheels' collision radius reduced by `loss` [m]."""
    root = ET.parse(path).getroot()
    joints = {j.get("name"): j for j in root.findall("joint")}
    rear: set[str | None] = set()
    for name in REAR_JOINTS:
        if name not in joints or joints[name].find("child") is None:
            raise UserError(f"{path}: URDF lacks the joint {name}")
        rear.add(cast(ET.Element, joints[name].find("child")).get("link"))
    for link in root.findall("link"):
        if link.get("name") in rear:
            for shape in link.findall("collision/geometry/*[@radius]"):
                shape.set("radius", repr(float(cast(str, shape.get("radius"))) - loss))
    for mesh in root.iter("mesh"):  # the copy lives elsewhere: keep mesh paths valid
        name = mesh.get("filename", "")
        if name and "://" not in name and not Path(name).is_absolute():
            mesh.set("filename", str((path.parent / name).resolve()))
    return ET.tostring(root, encoding="unicode")


def apply_slip(client: BulletClient, body: int, ground: int, joints: dict[str, JointInfo], slip: SlipParams) -> None:
    """Set the wheels' and the floor's contact friction."""
    for name in WHEEL_JOINTS:
        client.changeDynamics(body, joints[name].joint_index, lateralFriction=slip.wheel_friction,
                              rollingFriction=slip.rolling_friction,
                              spinningFriction=slip.spinning_friction)
    client.changeDynamics(ground, -1, lateralFriction=slip.floor_friction)
