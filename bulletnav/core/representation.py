"""The paper's input, output and context representations (sections 2, 5, 6).

Pure numpy. Every angle here is in the *goal frame* (0 = the direction from
the robot to the goal, counter-clockwise positive) unless a name says world.
Sector conventions come from core/interfaces.py: input sector k covers goal
angles [15k, 15k+15) deg, output unit k is the direction 30k deg, steering
unit j is the front-wheel angle -45 + 15j deg.

Ranges (equations 1-2): R_r = min(d_g, R_x); a range r <= R_r is coded
r - R_r (negative: an object nearer than the goal), anything farther,
including inf (no echo), is free space R_f = R_x.

Outputs: a Gaussian (sigma 15 deg, peak 1) over the 12 directions, circular
distance; decoding takes the most active unit (lowest index on a tie).
Steering: a Gaussian (sigma 15 deg, peak 1) over the 7 steering angles, not
circular (the wheel stops at +-45 deg); decoding takes the most active unit.

Context units (equation 4), 12 units on the output directions:
    c_i = alpha * rotate(c_(i-1), delta_i) + G(psi_i)
where G is the output Gaussian and
  * delta_i = gamma_i - gamma_(i-1) [rad] is how far the world bearing of
    the goal direction, gamma, turned counter-clockwise between step i-1
    and step i. The previous context was written in the old goal frame, so
    it is carried into the new one: rotate(c, delta)[k] is c read at old
    frame angle 30k + delta deg, by circular linear interpolation between
    its two neighbouring units (an exact shift when delta is a multiple of
    30 deg; no rotation when delta = 0).
  * psi_i is F of the previous step, expressed in the *current* goal frame:
    point robot: the direction of the most active output of step i-1 minus
    delta_i (the same world direction of motion, seen from the new goal
    frame); tricycle: the heading reached at the end of step i-1 minus the
    goal bearing gamma_i (section 6: "the heading angle at the end of the
    motion step ... with respect to the goal direction").
  * c_0 = 0 (a trajectory starts without context).

Mirror images (section 5, the left-right symmetry about the goal direction):
inputs k -> 23 - k, outputs and contexts k -> -k mod 12, steering j -> 6 - j,
angles a -> -a, goal-bearing changes delta -> -delta.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import cast

import numpy as np

from bulletnav.core.arrays import BoolArray, FloatArray, IntArray
from bulletnav.core.batch import libm
from bulletnav.core.geometry import wrap_angle
from bulletnav.core.interfaces import DIRECTION_STEP, N_DIRECTIONS, N_SECTORS, STEER_ANGLES

SIGMA = math.radians(15.0)  # [rad] width of the output, context and steering Gaussians
ALPHA = 0.3  # memory of the context units (section 5)
# cast: numpy's stubs type an int array times a float as floating[Any]; it is float64
DIRECTION_ANGLES = cast("FloatArray", np.arange(N_DIRECTIONS) * DIRECTION_STEP)  # (12,) [rad] goal frame
_MIRROR_DIRECTIONS = (-np.arange(N_DIRECTIONS)) % N_DIRECTIONS


# ---- ranges: equations 1 and 2 ----------------------------------------------

def reactive_range(goal_distance: float, max_range: float) -> float:
    """R_r = min(d_g, R_x) [m] (equation 1)."""
    return min(float(goal_distance), float(max_range))


def occupied(ranges: FloatArray, goal_distance: float, max_range: float) -> BoolArray:
    """Which sectors hold an object within the reactive range (bool, same shape)."""
    return np.asarray(ranges, float) <= reactive_range(goal_distance, max_range)


def transform_ranges(ranges: FloatArray, goal_distance: float, max_range: float) -> FloatArray:
    """Net inputs r_T (equation 2): r - R_r when r <= R_r, else R_f = R_x. inf is free."""
    r = np.asarray(ranges, float)
    rr = reactive_range(goal_distance, max_range)
    return np.where(r <= rr, r - rr, float(max_range))


# ---- codings ----------------------------------------------------------------

def _gauss(d: FloatArray, sigma: float) -> FloatArray:
    return libm.exp(-0.5 * (d / sigma) ** 2)  # math's exp: numpy's differs by CPU (issue 24)


def encode_direction(angle: float, sigma: float = SIGMA) -> FloatArray:
    """(12,) Gaussian peaked on goal-frame angle [rad], circular distance."""
    return _gauss(wrap_angle(DIRECTION_ANGLES - float(angle)), sigma)


def decode_direction(outputs: FloatArray) -> float:
    """Goal-frame direction [rad] in [-pi, pi) of the most active output unit."""
    return float(wrap_angle(DIRECTION_ANGLES[int(np.argmax(outputs))]))


def direction_index(angle: float) -> int:
    """Index of the output direction nearest to a goal-frame angle [rad]."""
    return int(round(float(wrap_angle(float(angle))) / DIRECTION_STEP)) % N_DIRECTIONS


def encode_steer(steer: float, sigma: float = SIGMA) -> FloatArray:
    """(7,) Gaussian over the steering angles peaked on steer [rad]."""
    return _gauss(STEER_ANGLES - float(steer), sigma)


def decode_steer(outputs: FloatArray) -> float:
    """Steering angle [rad] of the most active steering unit."""
    return float(STEER_ANGLES[int(np.argmax(outputs))])


# ---- context units: equation 4 ----------------------------------------------

def rotate_context(context: FloatArray, delta: float) -> FloatArray:
    """Carry a context from the old goal frame into one turned by delta [rad] (ccw).

    Unit k of the result is the old context read at angle 30k deg + delta,
    by circular linear interpolation."""
    c: FloatArray = np.asarray(context, float)
    pos = (np.arange(N_DIRECTIONS) + float(delta) / DIRECTION_STEP) % N_DIRECTIONS
    lo: IntArray = np.floor(pos).astype(int) % N_DIRECTIONS
    frac: FloatArray = pos - np.floor(pos)
    return (1.0 - frac) * c[lo] + frac * c[(lo + 1) % N_DIRECTIONS]


def next_context(previous: FloatArray, delta: float, psi: float, alpha: float = ALPHA) -> FloatArray:
    """c_i = alpha * rotate(c_(i-1), delta) + G(psi) (see the module docstring)."""
    return alpha * rotate_context(previous, delta) + encode_direction(psi)


def point_context_angle(outputs: FloatArray, delta: float) -> float:
    """psi for the point robot: the most active direction of step i-1 in the new goal frame."""
    return float(wrap_angle(decode_direction(outputs) - float(delta)))


def tricycle_context_angle(heading: float, goal_bearing_world: float) -> float:
    """psi for the tricycle: new heading relative to the new goal direction [rad]."""
    return float(wrap_angle(float(heading) - float(goal_bearing_world)))


@dataclass(frozen=True)
class ContextConfig:
    """How a trajectory keeps its context units (equation 4)."""
    robot: str = "point"  # whose F: "point" (direction chosen) | "tricycle" (heading reached)
    alpha: float = ALPHA  # [-] memory of the previous context, in [0, 1)
    units: int = N_DIRECTIONS  # [-] one context unit per output direction

    def __post_init__(self) -> None:
        if self.robot not in ("point", "tricycle") or not 0 <= self.alpha < 1 or self.units != N_DIRECTIONS:
            raise ValueError(f"need robot point|tricycle, 0 <= alpha < 1, {N_DIRECTIONS} units: {self}")


class ContextTracker:
    """The context units of one trajectory, step by step (equation 4).

    Each step calls update() with the goal's world bearing gamma_i (and, for the
    tricycle, the heading now); the point robot then tells its chosen direction
    with decided(). The first step after reset() keeps c_0 = 0."""

    def __init__(self, config: ContextConfig = ContextConfig()) -> None:
        self.config = config
        self.reset()

    def reset(self) -> None:
        self.context = np.zeros(self.config.units)
        self.gamma: float | None = None  # [rad] world bearing of the goal at the last update
        self.delta, self.psi = 0.0, math.nan  # [rad] of the last update (0, nan at the first)
        self._direction = math.nan  # [rad] the point robot's last chosen direction, goal frame

    def update(self, gamma: float, heading: float = math.nan) -> FloatArray:
        """c_i from the goal bearing gamma [rad] (and the heading [rad] for the tricycle)."""
        if self.gamma is not None:
            self.delta = float(wrap_angle(gamma - self.gamma))
            self.psi = (tricycle_context_angle(heading, gamma) if self.config.robot == "tricycle"
                        else float(wrap_angle(self._direction - self.delta)))
            self.context = next_context(self.context, self.delta, self.psi, self.config.alpha)
        self.gamma = gamma
        return self.context

    def decided(self, direction: float) -> None:
        """The point robot's chosen direction [rad], goal frame: F of the next update."""
        self._direction = float(direction)


# ---- mirror images ----------------------------------------------------------

def mirror_inputs(x: FloatArray) -> FloatArray:
    """Sector k -> 23 - k on the last axis (ranges or transformed ranges)."""
    x = np.asarray(x)
    assert x.shape[-1] == N_SECTORS, x.shape
    return x[..., ::-1].copy()


def mirror_directions(x: FloatArray) -> FloatArray:
    """Output or context unit k -> -k mod 12 on the last axis."""
    return np.asarray(x)[..., _MIRROR_DIRECTIONS].copy()


mirror_context = mirror_directions


def mirror_steer(x: FloatArray) -> FloatArray:
    """Steering unit j -> 6 - j on the last axis."""
    return np.asarray(x)[..., ::-1].copy()
