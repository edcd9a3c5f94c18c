"""The oracle's planner and validity test: closed-form, narrow-gap, blocked and seeded cases."""
import math

import numpy as np
import pytest
from oracle_worlds import GAP, PARTITION_X, empty, partition

from bulletnav.core.geometry import Pose2, Shapes2D, rect_collides, rect_corners
from bulletnav.core.robot.kinematics import TricycleParams
from bulletnav.navigators.oracle import oracle_feasible, oracle_plan
from bulletnav.navigators.oracle.navigator import plan_for
from bulletnav.navigators.oracle.plan import GOAL_REACHES, PlanConfig
from bulletnav.navigators.oracle.validity import SAFETY_MARGIN, Body, Validity

TRICYCLE = Body(TricycleParams())


def _length(poses: np.ndarray) -> float:
    return float(np.hypot(*np.diff(poses[:, :2], axis=0).T).sum())


def test_the_footprint_test_is_the_robots_contact_test_grown_by_the_margin():
    w = partition()
    shapes, p = Shapes2D.from_world(w), TRICYCLE.params
    rng = np.random.default_rng(3)
    for margin in (0.0, SAFETY_MARGIN):
        valid = Validity(shapes, TRICYCLE, margin)
        for x, y, t in rng.uniform((0, 0, -math.pi), (*w.arena, math.pi), (400, 3)):
            corners = rect_corners(Pose2(x, y, t), p.length + 2 * margin, p.width + 2 * margin, p.footprint_offset)
            assert valid(x, y, t) == (not rect_collides(shapes, corners))


def test_the_point_robots_disc_keeps_the_margin():
    shapes = Shapes2D.from_world(partition())
    valid = Validity(shapes, Body(None, 0.1))
    assert not valid(PARTITION_X - 0.1 - 0.1 - SAFETY_MARGIN + 0.01, 1.0, 0.0)
    assert valid(PARTITION_X - 0.1 - 0.1 - SAFETY_MARGIN - 0.01, 1.0, 0.0)


@pytest.mark.parametrize("body", [TRICYCLE, Body(None, 0.0)], ids=["tricycle", "point"])
def test_an_empty_arena_gives_the_straight_line(body):
    w = empty()
    path = plan_for(w, body, w.tasks[0].start, w.tasks[0].goal, seed=1)
    assert path is not None
    assert _length(path) == pytest.approx(4.0, rel=0.01)  # closed form: |goal - start| = 4 m
    assert np.allclose(path[0, :2], (1.0, 2.0)) and np.allclose(path[-1, :2], (5.0, 2.0), atol=0.03)
    assert np.abs(path[:, 1] - 2.0).max() < 0.05  # on the line


def test_the_tricycle_passes_the_0_9_m_gap_on_valid_states_only():
    w = partition()
    path = plan_for(w, TRICYCLE, w.tasks[0].start, w.tasks[0].goal, seed=1)
    assert path is not None
    assert Validity(Shapes2D.from_world(w), TRICYCLE).path_valid(path)  # the margin kept all along
    crossing = path[np.argmin(np.abs(path[:, 0] - PARTITION_X))]
    assert GAP[0] < crossing[1] < GAP[1]
    # no shorter than going through the gap's lower corner, on both sides
    corner = (PARTITION_X, GAP[0] + TRICYCLE.params.width / 2)
    assert _length(path) >= 2 * math.hypot(corner[0] - 1.0, corner[1] - 1.0) - 0.05
    steps = np.hypot(*np.diff(path[:, :2], axis=0).T)
    assert steps.max() < 0.03  # sampled every ~2 cm


def test_a_blocked_world_has_no_plan():
    w = partition(gap=False)  # a tenth of the default budget: no budget finds a path here (~40 s -> 4 s)
    small = PlanConfig(iterations=1000, max_iterations=2000)
    assert not oracle_feasible(w, w.tasks[0], seed=0, config=small)
    assert not oracle_feasible(w, w.tasks[0], robot="point", seed=0, config=small)
    w = partition()
    assert oracle_feasible(w, w.tasks[0], robot="point", seed=0)
    path = oracle_plan(w, w.tasks[0], robot="point", seed=0, point_radius=0.1)
    # its polyline, checked 5 mm apart: OMPL checked it every 2 cm, so allow 1 cm of the margin
    grazing = Validity(Shapes2D.from_world(w), Body(None, 0.1), SAFETY_MARGIN - 0.01)
    assert path is not None and grazing.path_valid(path, 0.005)


def test_the_same_seed_gives_the_same_plan():
    w = partition()
    a, b = (plan_for(w, TRICYCLE, w.tasks[0].start, w.tasks[0].goal, seed=5) for _ in range(2))
    assert a is not None and b is not None and a.tobytes() == b.tobytes()


def test_a_goal_too_near_a_wall_for_the_body_is_reached_within_the_tolerance():
    w = empty(goal=(5.0, 0.26))  # the tricycle's half-width 0.23 m + 0.05 m margin does not fit
    path = plan_for(w, TRICYCLE, w.tasks[0].start, w.tasks[0].goal, seed=2)
    assert path is not None and Validity(Shapes2D.from_world(w), TRICYCLE).path_valid(path)
    assert np.hypot(*(path[-1, :2] - (5.0, 0.26))) == pytest.approx(GOAL_REACHES[1], abs=0.03)


def test_a_start_within_the_margin_is_planned_with_a_narrower_margin():
    w = empty(start=(1.0, 0.26, 0.0))
    path = plan_for(w, TRICYCLE, w.tasks[0].start, w.tasks[0].goal, seed=2)
    assert path is not None and np.allclose(path[0], (1.0, 0.26, 0.0))
    assert Validity(Shapes2D.from_world(w), TRICYCLE, SAFETY_MARGIN / 2).path_valid(path)
