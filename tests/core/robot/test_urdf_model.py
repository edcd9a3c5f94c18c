"""The URDF is the one source of the tricycle's dimensions (core/robot/urdf_model.py)."""
import json
import math
import subprocess
import sys

import pytest

from bulletnav.core.robot.kinematics import FROM_URDF, TricycleParams
from bulletnav.core.robot.urdf_model import tricycle_values
from bulletnav.errors import UserError
from bulletnav.resources import urdf_path
from patience import HUNG

SHIPPED = urdf_path().read_text()
# the numbers TricycleParams held before the URDF became their source (byte-identical results)
BEFORE = dict(length=0.53, width=0.46, wheelbase=0.40, track=0.40, wheel_radius=0.06,
              footprint_offset=0.20, sonar_offset=0.20, sonar_height=0.40,
              max_steer=math.radians(45.0), steer_rate=math.radians(120.0), max_accel=0.5,
              max_speed=0.6, wheel_torque=3.0, steer_torque=5.0, mass_chassis=11.0,
              mass_rear_wheel=1.0, mass_front_wheel=0.6, mass_fork=0.3, mass_sonar=0.3)


def edited(tmp_path, *pairs: tuple[str, str]):
    """A copy of the shipped URDF with each (old, new) text replaced once."""
    text = SHIPPED
    for old, new in pairs:
        assert text.count(old) >= 1, old
        text = text.replace(old, new, 1)
    path = tmp_path / "robot.urdf"
    path.write_text(text)
    return path


def test_the_shipped_urdf_gives_exactly_the_old_numbers():
    p = TricycleParams()
    assert {k: getattr(p, k) for k in BEFORE} == BEFORE
    assert all(type(getattr(p, k)) is float for k in BEFORE)  # no FROM_URDF sentinel left
    assert TricycleParams.from_urdf() == p == TricycleParams.from_urdf(urdf_path())


def test_every_dimension_follows_the_file(tmp_path):
    path = edited(tmp_path,
                  ('<origin xyz="0 0.20 0"', '<origin xyz="0 0.21 0"'),
                  ('<origin xyz="0 -0.20 0"', '<origin xyz="0 -0.21 0"'),
                  ('<origin xyz="0.40 0 0"', '<origin xyz="0.45 0 0"'),
                  ('soft_lower_limit="-0.7853981633974483" soft_upper_limit="0.7853981633974483"',
                   'soft_lower_limit="-0.5" soft_upper_limit="0.5"'),
                  ('velocity="2.0943951023931953"', 'velocity="1.5"'),
                  ('<origin xyz="0.20 0 0.34"', '<origin xyz="0.15 0 0.38"'),
                  ('<mass value="11.0"/>', '<mass value="12.5"/>'))
    text = path.read_text().replace('radius="0.06"', 'radius="0.07"')  # all three wheels
    path.write_text(text)
    p = TricycleParams.from_urdf(path)
    assert (p.track, p.wheelbase, p.max_steer, p.steer_rate) == (0.42, 0.45, 0.5, 1.5)
    assert (p.wheel_radius, p.sonar_offset, p.mass_chassis) == (0.07, 0.15, 12.5)
    assert p.sonar_height == pytest.approx(0.38 + 0.07)  # joint height above the axle + axle height
    assert TricycleParams.from_urdf(path, max_speed=0.4).max_speed == 0.4  # a drive limit, not in a URDF


def test_without_soft_limits_the_hard_ones_count(tmp_path):
    start = SHIPPED.index("    <safety_controller")
    end = SHIPPED.index("/>", start) + 3
    path = tmp_path / "hard.urdf"
    path.write_text(SHIPPED[:start] + SHIPPED[end:])
    assert tricycle_values(path)["max_steer"] == 0.7853982


BREACHES = {
    "rear wheels off the axle": ((('<origin xyz="0 0.20 0"', '<origin xyz="0.05 0.20 0"'),), "rear axle midpoint"),
    "asymmetric track": ((('<origin xyz="0 -0.20 0"', '<origin xyz="0 -0.25 0"'),), "rear wheel joints at"),
    "asymmetric steering": ((('soft_lower_limit="-0.7853981633974483"', 'soft_lower_limit="-0.6"'),),
                            "expected +-max_steer"),
    "soft beyond hard": ((('soft_upper_limit="0.7853981633974483"', 'soft_upper_limit="0.9"'),),
                         "outside the hard limits"),
    "steering behind the axle": ((('<origin xyz="0.40 0 0"', '<origin xyz="-0.40 0 0"'),), "ahead of the rear axle"),
    "no footprint box": ((('<collision>\n      <origin xyz="0.20 0 0.16" rpy="0 0 0"/>\n      '
                           '<geometry><box size="0.53 0.46 0.12"/></geometry>',
                           '<collision>\n      <origin xyz="0.20 0 0.16" rpy="0 0 0"/>\n      '
                           '<geometry><sphere radius="0.2"/></geometry>'),), "footprint <box>"),
    "missing joint": ((('name="sonar_joint"', 'name="sonar_mast_joint"'),), "lacks the joint(s) sonar_joint"),
    "zero mass": ((('<mass value="0.3"/>', '<mass value="0"/>'),), "expected a mass"),
}


@pytest.mark.parametrize("kind", sorted(BREACHES))
def test_a_robot_file_that_breaks_a_convention_is_one_line(kind, tmp_path):
    pairs, needle = BREACHES[kind]
    path = edited(tmp_path, *pairs)
    with pytest.raises(UserError) as err:
        TricycleParams.from_urdf(path)
    message = str(err.value)
    assert message.startswith(f"{path}: ") and "\n" not in message and needle in message, message


def test_numbers_that_make_no_tricycle_are_a_value_error(tmp_path):
    path = edited(tmp_path, ('<origin xyz="0 0.20 0"', '<origin xyz="0 0.30 0"'),
                  ('<origin xyz="0 -0.20 0"', '<origin xyz="0 -0.30 0"'))  # track 0.6 > width 0.46
    with pytest.raises(ValueError, match="track"):
        TricycleParams.from_urdf(path)


def test_a_nan_passed_on_purpose_is_not_the_default():
    assert math.isnan(FROM_URDF)
    with pytest.raises(ValueError, match="wheelbase"):
        TricycleParams(wheelbase=math.nan)


def test_core_imports_yourdfpy_only_when_a_robot_is_read():
    script = ("import sys, json; import bulletnav.core.robot.kinematics, bulletnav.core.robot.robots, "
              "bulletnav.runner.options; before = 'yourdfpy' in sys.modules or 'trimesh' in sys.modules; "
              "from bulletnav.core.robot.kinematics import TricycleParams; TricycleParams(); "
              "print(json.dumps([before, 'yourdfpy' in sys.modules]))")
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=HUNG)
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout) == [False, True]
