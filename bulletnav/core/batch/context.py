"""Equations 1, 2 and 4 for many trajectories at once (core/representation.py, row by row).

BatchContext holds the ContextTracker state of N trajectories as arrays; the
functions repeat representation's elementwise arithmetic on (N, ...) arrays.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bulletnav.core.arrays import BoolArray, FloatArray, IntArray
from bulletnav.core.batch import libm
from bulletnav.core.geometry import wrap_angle
from bulletnav.core.interfaces import DIRECTION_STEP, N_DIRECTIONS, STEER_ANGLES
from bulletnav.core.representation import ALPHA, DIRECTION_ANGLES, SIGMA


def transform_ranges(ranges: FloatArray, goal_distance: FloatArray, max_range: float) -> FloatArray:
    """(N, 24) net inputs r_T (equation 2) with R_r = min(d_g, R_x) per row (equation 1)."""
    rr = np.minimum(goal_distance, float(max_range))[:, None]
    out: FloatArray = np.where(ranges <= rr, ranges - rr, float(max_range))
    return out


def encode_direction(angle: FloatArray) -> FloatArray:
    """(N, 12) Gaussians peaked on goal-frame angles (N,) [rad], circular distance."""
    d = wrap_angle(DIRECTION_ANGLES[None, :] - angle[:, None])
    out: FloatArray = libm.exp(-0.5 * (d / SIGMA) ** 2)  # as core/representation.py's
    return out


def rotate_context(context: FloatArray, delta: FloatArray) -> FloatArray:
    """(N, 12) contexts carried into goal frames turned by delta (N,) [rad] (ccw)."""
    pos = (np.arange(N_DIRECTIONS)[None, :] + delta[:, None] / DIRECTION_STEP) % N_DIRECTIONS
    lo: IntArray = np.floor(pos).astype(int) % N_DIRECTIONS
    frac = pos - np.floor(pos)
    rows = np.arange(len(context))[:, None]
    out: FloatArray = (1.0 - frac) * context[rows, lo] + frac * context[rows, (lo + 1) % N_DIRECTIONS]
    return out


def decode_direction(outputs: FloatArray) -> FloatArray:
    """(N,) goal-frame direction [rad] in [-pi, pi) of each row's most active unit."""
    angle: FloatArray = wrap_angle(DIRECTION_ANGLES[np.argmax(outputs, axis=1)])
    return angle


def decode_steer(outputs: FloatArray) -> FloatArray:
    """(N,) steering angle [rad] of each row's most active steering unit."""
    steer: FloatArray = STEER_ANGLES[np.argmax(outputs, axis=1)]
    return steer


@dataclass
class BatchContext:
    """The ContextTracker of N trajectories: c_0 = 0, then equation 4 at every update."""
    context: FloatArray  # (N, 12)
    gamma: FloatArray  # (N,) [rad] goal world bearing at the last update
    started: BoolArray  # (N,) updated at least once
    direction: FloatArray  # (N,) [rad] the point robot's last chosen direction, goal frame
    robot: str = "point"  # whose F: "point" | "tricycle"
    alpha: float = ALPHA

    @staticmethod
    def zeros(n: int, robot: str, alpha: float = ALPHA) -> BatchContext:
        return BatchContext(np.zeros((n, N_DIRECTIONS)), np.zeros(n), np.zeros(n, bool),
                            np.full(n, np.nan), robot, alpha)

    def take(self, rows: IntArray) -> BatchContext:
        return BatchContext(self.context[rows], self.gamma[rows], self.started[rows],
                            self.direction[rows], self.robot, self.alpha)

    def update(self, gamma: FloatArray, heading: FloatArray) -> FloatArray:
        """c_i of every row from the goal bearings gamma (N,) and headings (N,) [rad]."""
        if self.started.any():
            delta = wrap_angle(gamma - self.gamma)
            psi = wrap_angle(heading - gamma) if self.robot == "tricycle" else wrap_angle(self.direction - delta)
            new = self.alpha * rotate_context(self.context, delta) + encode_direction(psi)
            self.context = np.where(self.started[:, None], new, self.context)
        self.gamma, self.started = gamma.copy(), np.ones(len(gamma), bool)
        return self.context
