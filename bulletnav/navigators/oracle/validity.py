"""What the oracle may occupy: the robot's body against the world's true 2D shapes.

The test is the robots' own contact test (core/geometry.py) on a body grown
by SAFETY_MARGIN on every side, so that a planned path keeps that far from
every object and the follower's small errors never turn into contacts:
  tricycle -> rect_collides on the footprint rectangle (TricycleParams: length,
              width, footprint_offset), grown by the margin;
  point    -> the disc of point_radius + margin round the position (the point
              robot moves exactly along its plan, so the margin only keeps a
              distance; it is a point when point_radius = 0).
The margin, 0.05 m, covers pure pursuit cutting the planned arcs (lookahead^2
/ 8 R = 0.02 m at 0.3 m lookahead on a 0.5 m radius) and the steering servo's
lag; a robot that strays farther is replanned (navigator.py). A narrower
margin is tried when the start itself lies within the margin of an object.
Pure numpy: the tests check plans with it without OMPL.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from bulletnav.core.geometry import Pose2, Shapes2D, clearance, rect_collides, rect_corners
from bulletnav.core.robot.kinematics import TricycleParams

SAFETY_MARGIN = 0.05  # [m] the planned body is grown by this on every side


@dataclass(frozen=True)
class Body:
    """The robot the oracle plans for: a tricycle (params) or a point robot's disc."""
    params: TricycleParams | None  # None: the point robot
    point_radius: float = 0.0  # [m] the point robot's disc (0: a point)

    def __post_init__(self) -> None:
        if not (math.isfinite(self.point_radius) and self.point_radius >= 0):
            raise ValueError(f"Body.point_radius must be finite and >= 0, got {self.point_radius}")


class Validity:
    """valid(x, y, theta): is the body, grown by `margin` [m], clear of every shape?

    A tricycle's footprint is decided by the cheap clearance of its centre first
    (clear beyond the rectangle's half-diagonal, blocked within its half-width)
    and by rect_collides only in between: the same answer, fewer box loops."""

    def __init__(self, shapes: Shapes2D, body: Body, margin: float = SAFETY_MARGIN) -> None:
        if not (math.isfinite(margin) and margin >= 0):
            raise ValueError(f"margin must be finite and >= 0 [m], got {margin}")
        self.shapes, self.body, self.margin = shapes, body, float(margin)
        p = body.params
        if p is not None:
            self.length, self.width = p.length + 2 * margin, p.width + 2 * margin
            self.offset = p.footprint_offset
            self.outer = math.hypot(self.length, self.width) / 2  # [m] circumscribed radius
            self.inner = min(self.length, self.width) / 2  # [m] inscribed radius
        self.disc = body.point_radius + margin  # [m] the point robot's grown disc

    def __call__(self, x: float, y: float, theta: float) -> bool:
        if self.body.params is None:
            return bool(clearance(self.shapes, np.array([[x, y]]))[0] > self.disc)
        c = (x + self.offset * math.cos(theta), y + self.offset * math.sin(theta))
        free = float(clearance(self.shapes, np.array([c]))[0])
        if free > self.outer:
            return True
        if free < self.inner:
            return False
        return not rect_collides(self.shapes, rect_corners(Pose2(x, y, theta), self.length, self.width,
                                                          self.offset))

    def path_valid(self, poses: np.ndarray, spacing: float | None = None) -> bool:
        """Is every pose of a path (N, 3) valid, and, with `spacing` [m], every pose that far
        apart on its segments (with the segment's heading: a point robot's polyline)? OMPL
        checks motions at its resolution, so between its checks a body may graze the margin."""
        if spacing is None:
            return all(self(float(x), float(y), float(t)) for x, y, t in poses)
        for a, b in zip(poses[:-1], poses[1:], strict=True):
            n = max(1, math.ceil(float(np.hypot(*(b[:2] - a[:2]))) / spacing))
            for t in np.arange(n) / n:
                x, y = a[:2] + t * (b[:2] - a[:2])
                if not self(float(x), float(y), float(a[2])):
                    return False
        x, y, theta = poses[-1]
        return self(float(x), float(y), float(theta))
