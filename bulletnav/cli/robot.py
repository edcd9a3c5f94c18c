"""`bulletnav robot circle|straight`: calibration drives of the PyBullet tricycle.

circle: hold a steering angle and measure the circle the rear axle midpoint
draws (its radius against wheelbase / tan(steer), its spread, the odometry
drift). straight: drive until odometry reads the distance, then compare
with the true distance (what a tape measure would show).
"""
from __future__ import annotations

import argparse
import math
import sys

from bulletnav.cli.common import add_actions, add_json, emit_json, finite_float, positive_float
from bulletnav.core.robot.kinematics import TricycleParams
from bulletnav.errors import UserError
from bulletnav.sim.robot_diag import circle_drive, straight_drive
from bulletnav.sim.robot_parts import SlipParams

MAX_STEER_DEG = 45.0  # docs/spec.md §4.2: the front wheel steers within +-45 deg
MAX_SECONDS = 3600.0  # [s] a drive longer than an hour is a typo
MAX_DISTANCE = 1000.0  # [m]


def steer_deg(text: str) -> float:
    value = finite_float(text)
    if value == 0 or abs(value) > MAX_STEER_DEG:
        raise argparse.ArgumentTypeError(f"must be non-zero and within +-{MAX_STEER_DEG:g} deg, got {text!r}")
    return value


def _bounded(limit: float):
    def parse(text: str) -> float:
        value = positive_float(text)
        if value > limit:
            raise argparse.ArgumentTypeError(f"must be <= {limit:g}, got {text!r}")
        return value
    return parse


def _common(parser) -> None:
    parser.add_argument("--speed", type=_bounded(TricycleParams.max_speed), required=True,
                        metavar="M_PER_S", help="forward speed of the rear axle [m/s]")
    parser.add_argument("--slip", choices=("on", "off"), default="on",
                        help="on: the documented slip model (default); off: ideal grip")
    parser.add_argument("--heading", type=finite_float, default=0.0, metavar="DEG",
                        help="starting heading [deg] (default 0)")
    parser.add_argument("--urdf", default=None, metavar="FILE", help="robot URDF (default the shipped one)")
    add_json(parser)


def register(sub) -> None:
    rsub = add_actions(sub, "robot", "the tricycle in PyBullet: circle and straight calibration drives",
                       "circle or straight")
    circle = rsub.add_parser("circle", help="drive a circle on an empty floor and measure it")
    circle.add_argument("--steer", type=steer_deg, required=True, metavar="DEG",
                        help="steering angle [deg], + = left, within +-45")
    circle.add_argument("--seconds", type=_bounded(MAX_SECONDS), required=True, metavar="S",
                        help="how long to drive [s]")
    _common(circle)
    circle.set_defaults(func=_circle)
    straight = rsub.add_parser("straight", help="drive straight by odometry and compare with the truth")
    straight.add_argument("--distance", type=_bounded(MAX_DISTANCE), required=True, metavar="M",
                          help="distance dead reckoning should cover [m]")
    _common(straight)
    straight.set_defaults(func=_straight)


def _slip(args):
    return SlipParams() if args.slip == "on" else SlipParams.off()


def _circle(args) -> int:
    try:
        doc = circle_drive(math.radians(args.steer), args.speed, args.seconds, _slip(args),
                           math.radians(args.heading), urdf=args.urdf)
    except ValueError as err:
        raise UserError(f"--seconds {args.seconds:g}: {err}") from None
    doc.update(steer_deg=args.steer, speed=args.speed, seconds=args.seconds, slip=args.slip,
               heading_deg=args.heading)
    _report(args, doc, ("radius_measured", "radius_kinematic", "radius_spread", "final_drift"))
    return 0


def _straight(args) -> int:
    doc = straight_drive(args.speed, args.distance, _slip(args), math.radians(args.heading), urdf=args.urdf)
    doc.update(speed=args.speed, distance=args.distance, slip=args.slip, heading_deg=args.heading)
    _report(args, doc, ("distance_true", "distance_odometry", "final_drift", "lateral_error"))
    return 0


def _report(args, doc: dict, keys: tuple[str, ...]) -> None:
    if args.json:
        emit_json(doc)
        return
    for key in keys:
        sys.stdout.write(f"{key:>18}: {doc[key]:.4f} m\n")
