"""Equations 1-4, the codings, the context carry-over and the mirror images."""
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from bulletnav.core import representation as rep
from bulletnav.core.geometry import wrap_angle
from bulletnav.core.interfaces import N_SECTORS, SECTOR_WIDTH, STEER_ANGLES

angles = st.floats(-math.pi, math.pi, allow_nan=False)
vec24 = st.lists(st.floats(-2.0, 2.0, allow_nan=False), min_size=24, max_size=24).map(np.array)
vec12 = st.lists(st.floats(0.0, 2.0, allow_nan=False), min_size=12, max_size=12).map(np.array)


def test_range_transform_goal_far_and_near():
    r = np.array([0.3, 0.99, 1.0, 1.2, np.inf] + [np.inf] * 19)
    far = rep.transform_ranges(r, goal_distance=5.0, max_range=1.0)
    assert np.allclose(far[:5], [0.3 - 1.0, 0.99 - 1.0, 0.0, 1.0, 1.0])
    near = rep.transform_ranges(r, goal_distance=0.5, max_range=1.0)  # R_r = 0.5
    assert np.allclose(near[:5], [0.3 - 0.5, 1.0, 1.0, 1.0, 1.0])
    assert rep.reactive_range(0.5, 1.0) == 0.5 and rep.reactive_range(3.0, 1.5) == 1.5


@given(angles)
@settings(deadline=None)
def test_decode_encoded_direction(a):
    k = rep.direction_index(a)  # the output direction nearest to a
    grid = float(wrap_angle(k * math.pi / 6))
    assert math.isclose(rep.decode_direction(rep.encode_direction(grid)), grid, abs_tol=1e-12)
    # an off-grid angle decodes to its nearest output direction
    assert math.isclose(rep.decode_direction(rep.encode_direction(a)), grid, abs_tol=1e-12) \
        or abs(abs(float(wrap_angle(a - grid))) - math.pi / 12) < 1e-9


def test_direction_code_is_circular_gaussian():
    code = rep.encode_direction(0.0)
    assert code[0] == 1.0 and math.isclose(code[1], code[11])
    assert math.isclose(code[1], math.exp(-0.5 * 4.0))  # 30 deg = 2 sigma
    assert np.allclose(rep.encode_direction(math.pi), np.roll(code, 6))


@given(st.integers(0, 6))
@settings(deadline=None)
def test_decode_encoded_steer(j):
    assert rep.decode_steer(rep.encode_steer(STEER_ANGLES[j])) == STEER_ANGLES[j]
    assert rep.encode_steer(STEER_ANGLES[j])[j] == 1.0


@given(vec24, vec12, st.lists(st.floats(0, 1), min_size=7, max_size=7).map(np.array))
@settings(deadline=None)
def test_mirroring_twice_is_identity(x, c, s):
    assert np.array_equal(rep.mirror_inputs(rep.mirror_inputs(x)), x)
    assert np.array_equal(rep.mirror_context(rep.mirror_context(c)), c)
    assert np.array_equal(rep.mirror_steer(rep.mirror_steer(s)), s)


@given(angles)
@settings(deadline=None, max_examples=50)
def test_mirror_of_a_code_is_the_code_of_the_mirror_angle(a):
    assert np.allclose(rep.mirror_directions(rep.encode_direction(a)), rep.encode_direction(-a))
    steer = float(np.clip(a, -math.pi / 4, math.pi / 4))
    assert np.allclose(rep.mirror_steer(rep.encode_steer(steer)), rep.encode_steer(-steer))


def _sector_of(angle):
    return int((angle % (2 * math.pi)) // SECTOR_WIDTH) % N_SECTORS


@given(st.floats(0.05, 14.95))
@settings(deadline=None)
def test_mirror_inputs_maps_sector_of_angle_to_sector_of_minus_angle(deg):
    for k in range(N_SECTORS):
        a = math.radians(15 * k + deg)
        assert 23 - _sector_of(a) == _sector_of(-a)


def _sector_ranges(robot, goal, points):
    """Min range per goal-frame 15 deg sector of a point cloud (an independent caster)."""
    d = points - robot
    bearing = math.atan2(goal[1] - robot[1], goal[0] - robot[0])
    ang = (np.arctan2(d[:, 1], d[:, 0]) - bearing) % (2 * math.pi)
    out = np.full(N_SECTORS, np.inf)
    np.minimum.at(out, (ang // SECTOR_WIDTH).astype(int) % N_SECTORS, np.hypot(d[:, 0], d[:, 1]))
    return out


@given(st.floats(-math.pi, math.pi), st.floats(-3, 3), st.floats(-3, 3), st.integers(0, 10_000))
@settings(deadline=None, max_examples=40)
def test_rotating_the_scene_with_its_goal_leaves_inputs_unchanged(rot, tx, ty, seed):
    rng = np.random.default_rng(seed)
    pts, robot, goal = rng.uniform(-2, 2, (60, 2)), np.zeros(2), rng.uniform(-3, 3, 2)
    c, s = math.cos(rot), math.sin(rot)
    R = np.array([[c, -s], [s, c]])
    move = lambda p: p @ R.T + np.array([tx, ty])  # noqa: E731
    dg = float(np.linalg.norm(goal))
    a = rep.transform_ranges(_sector_ranges(robot, goal, pts), dg, 1.0)
    b = rep.transform_ranges(_sector_ranges(move(robot), move(goal), move(pts)), dg, 1.0)
    # points on a sector boundary may fall either side after rounding: compare robustly
    assert np.mean(np.isclose(a, b, atol=1e-9)) > 0.9


def test_rotate_context_exact_shift_and_interpolation():
    c = rep.encode_direction(math.radians(60))
    # goal direction turned +30 deg: the same world direction is now at 30 deg
    assert np.allclose(rep.rotate_context(c, math.radians(30)), rep.encode_direction(math.radians(30)))
    half = rep.rotate_context(c, math.radians(15))
    assert np.allclose(half, 0.5 * (c + np.roll(c, -1)))
    assert np.array_equal(rep.rotate_context(c, 0.0), c)


@given(vec12, st.floats(-math.pi, math.pi))
@settings(deadline=None)
def test_rotate_context_mirrors_with_negated_delta(c, delta):
    left = rep.mirror_context(rep.rotate_context(c, delta))
    right = rep.rotate_context(rep.mirror_context(c), -delta)
    assert np.allclose(left, right)


def test_next_context_equation_4():
    o = rep.encode_direction(math.radians(90))
    delta = math.radians(30)
    psi = rep.point_context_angle(o, delta)
    assert math.isclose(psi, math.radians(60))
    c1 = rep.next_context(np.zeros(12), delta, psi)
    assert np.allclose(c1, rep.encode_direction(math.radians(60)))
    c2 = rep.next_context(c1, 0.0, 0.0)
    assert np.allclose(c2, 0.3 * c1 + rep.encode_direction(0.0))
    assert math.isclose(rep.tricycle_context_angle(1.0, 0.25), 0.75)


def _old_chain(gammas, fs, robot, alpha):
    """Equation 4 written out as the navigators wrote it before ContextTracker."""
    context, out = np.zeros(12), []
    for i, gamma in enumerate(gammas):
        if i:
            delta = float(wrap_angle(gamma - gammas[i - 1]))
            psi = (rep.tricycle_context_angle(fs[i], gamma) if robot == "tricycle"
                   else rep.point_context_angle(rep.encode_direction(fs[i - 1]), delta))
            context = rep.next_context(context, delta, psi, alpha)
        out.append(context)
    return out


@pytest.mark.parametrize("robot, alpha", [("point", 0.3), ("point", 0.0), ("tricycle", 0.3), ("tricycle", 0.7)])
def test_context_tracker_equals_the_next_context_chain(robot, alpha):
    rng = np.random.default_rng(7)
    gammas = rng.uniform(-math.pi, math.pi, 30)
    fs = rng.integers(12, size=30) * rep.DIRECTION_STEP if robot == "point" else rng.uniform(-4, 4, 30)
    tracker = rep.ContextTracker(rep.ContextConfig(robot, alpha))
    for _ in range(2):  # a reset starts the chain afresh
        tracker.reset()
        for gamma, f, old in zip(gammas, fs, _old_chain(gammas, fs, robot, alpha), strict=False):
            heading = f if robot == "tricycle" else math.nan
            assert np.array_equal(tracker.update(gamma, heading), old)
            tracker.decided(rep.decode_direction(rep.encode_direction(f)))


def test_context_tracker_first_step_and_config():
    tracker = rep.ContextTracker()
    assert np.array_equal(tracker.update(1.0), np.zeros(12))
    assert tracker.delta == 0.0 and math.isnan(tracker.psi) and tracker.gamma == 1.0
    tracker.decided(math.radians(90))
    c1 = tracker.update(1.0 + math.radians(30))
    assert math.isclose(tracker.delta, math.radians(30)) and math.isclose(tracker.psi, math.radians(60))
    assert np.allclose(c1, rep.encode_direction(math.radians(60)))
    for bad in (dict(robot="car"), dict(alpha=1.0), dict(alpha=-0.1), dict(units=7)):
        with pytest.raises(ValueError):
            rep.ContextConfig(**bad)


@given(st.floats(-math.pi, math.pi), st.floats(-2, 2), st.floats(-2, 2), st.integers(0, 10_000))
@settings(deadline=None, max_examples=25)
def test_rotating_a_world_with_its_goal_leaves_the_inputs_unchanged_raycast(rot, tx, ty, seed):
    """The same with the analytic caster's exact sector minima over boxes and cylinders."""
    from bulletnav.core.geometry import Shapes2D
    from bulletnav.core.sonar.raycast import sector_min_ranges
    from bulletnav.core.world.model import Box, Cylinder, World
    rng = np.random.default_rng(seed)
    c, s = math.cos(rot), math.sin(rot)
    move = lambda p: (c * p[0] - s * p[1] + tx, s * p[0] + c * p[1] + ty)  # noqa: E731
    boxes = [(tuple(rng.uniform(-2, 2, 2)), tuple(rng.uniform(0.2, 0.8, 2)), float(rng.uniform(-3, 3)))
             for _ in range(3)]
    cyls = [(tuple(rng.uniform(-2, 2, 2)), float(rng.uniform(0.1, 0.4))) for _ in range(2)]
    robot, goal = (0.0, 0.0), tuple(rng.uniform(-3, 3, 2))

    def inputs(f, yaw):
        w = World("w", (10.0, 10.0),
                  boxes=tuple(Box(f(b[0]), (*b[1], 0.5), b[2] + yaw) for b in boxes),
                  cylinders=tuple(Cylinder(f(cc[0]), cc[1], 0.5) for cc in cyls))
        o, g = f(robot), f(goal)
        r = sector_min_ranges(Shapes2D.from_world(w), o, math.atan2(g[1] - o[1], g[0] - o[0]))
        return rep.transform_ranges(r, math.dist(o, g), 1.0)

    a, b = inputs(lambda p: p, 0.0), inputs(move, rot)
    assert np.allclose(a, b, atol=1e-6)
