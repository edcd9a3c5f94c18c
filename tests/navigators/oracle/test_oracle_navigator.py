"""The oracle as a navigator: its follower, its privilege, and whole episodes."""
import math

import numpy as np
import pytest
from oracle_worlds import empty, partition

from bulletnav.core.geometry import Pose2
from bulletnav.core.robot.kinematics import TricycleParams
from bulletnav.navigators.base import Privilege
from bulletnav.navigators.oracle.follow import LOOKAHEAD, PathTracker, path_steer, point_step
from bulletnav.navigators.oracle.navigator import REPLAN_DISTANCE
from bulletnav.navigators.registry import build_navigator, label
from bulletnav.runner.batch import batchable
from bulletnav.runner.episode import run_episode
from bulletnav.runner.options import EpisodeOptions

KINEMATIC = {"navigator": "oracle", "robot": "tricycle", "dynamics": "kinematic", "sonar": "ideal"}
LINE = np.column_stack([np.linspace(0, 4, 201), np.zeros(201), np.zeros(201)])  # along x, every 2 cm


def test_pure_pursuit_steers_back_to_the_path_within_the_limit():
    tracker = PathTracker(LINE.copy())
    tracker.locate(1.0, 0.1)
    left_of_path = path_steer(tracker, Pose2(1.0, 0.1, 0.0), 0.4, math.radians(45))
    assert -math.radians(45) <= left_of_path < 0  # turns right, towards the line
    tracker.locate(1.0, 0.0)
    assert path_steer(tracker, Pose2(1.0, 0.0, 0.0), 0.4, math.radians(45)) == pytest.approx(0.0)
    # facing away: full lock, never beyond it
    assert abs(path_steer(tracker, Pose2(1.0, 0.0, math.pi), 0.4, math.radians(45))) == math.radians(45)
    assert tracker.point_at(tracker.arc[tracker.index] + LOOKAHEAD)[0] == pytest.approx(1.0 + LOOKAHEAD)


def test_the_point_robot_steps_along_the_polyline_never_past_a_corner():
    corner = PathTracker(np.array([[0.0, 0.0, 0.0], [0.3, 0.0, 0.0], [0.3, 1.0, 0.0]]))
    direction, length = point_step(corner, (0.0, 0.0), 0.2)
    assert (direction, length) == pytest.approx((0.0, 0.2))
    direction, length = point_step(corner, (0.2, 0.0), 0.2)
    assert (direction, length) == pytest.approx((0.0, 0.1))  # stops at the corner
    direction, length = point_step(corner, (0.3, 0.0), 0.2)
    assert (direction, length) == pytest.approx((math.pi / 2, 0.2))


def test_it_is_labelled_privileged_and_never_batched():
    assert label("oracle") == "oracle (privileged: true map)" and label("vfh") == "vfh"
    assert not batchable(EpisodeOptions(**KINEMATIC))
    nav = build_navigator(EpisodeOptions(**KINEMATIC).resolved())
    with pytest.raises(RuntimeError, match="granted the true map"):
        nav.reset(empty().tasks[0])
        nav.decide(None)


def test_a_straight_episode_is_the_straight_line():
    run = run_episode(empty(), 0, EpisodeOptions(**KINEMATIC)).run
    assert run["outcome"] == "success"
    # it stops at the goal tolerance (0.3 m) short of the 4 m line
    assert run["path_length"] == pytest.approx(4.0 - 0.3, abs=0.07)


def test_the_partition_is_passed():
    run = run_episode(partition(), 0, EpisodeOptions(**KINEMATIC)).run
    assert run["outcome"] == "success" and run["min_clearance"] > 0.02


@pytest.mark.slow  # ~40 s: the planner spends its whole budget; test_oracle_plan checks the no-plan itself
def test_a_blocked_partition_fails_cleanly():
    blocked = run_episode(partition(gap=False), 0, EpisodeOptions(**KINEMATIC, max_steps=20))
    assert blocked.outcome == "failure" and blocked.run["path_length"] == 0.0  # it never moved


def test_the_point_robot_passes_the_gap_exactly_on_its_plan():
    run = run_episode(partition(), 0, EpisodeOptions(navigator="oracle", robot="point", sonar="ideal")).run
    assert run["outcome"] == "success" and run["min_clearance"] >= 0.05 - 1e-9


def test_the_same_seed_gives_the_same_run():
    a, b = (run_episode(partition(), 0, EpisodeOptions(**KINEMATIC, seed=3)).run for _ in range(2))
    assert a == b and a["outcome"] == "success"


def test_it_replans_from_the_true_pose_when_it_strays():
    w = empty()
    nav = build_navigator(EpisodeOptions(**KINEMATIC).resolved())
    truth = [Pose2(*w.tasks[0].start)]
    nav.grant(Privilege(w, lambda: truth[0], TricycleParams(), 0.0, np.random.SeedSequence(1)))
    nav.reset(w.tasks[0])
    nav.decide(None)
    assert nav.plans == 1 and nav.tracker.poses[0, 1] == pytest.approx(2.0)
    truth[0] = Pose2(1.5, 2.0 + REPLAN_DISTANCE / 2, 0.0)  # within the distance: no new plan
    nav.decide(None)
    assert nav.plans == 1
    truth[0] = Pose2(2.0, 2.0 + 2 * REPLAN_DISTANCE, 0.0)  # slipped off: plan again from there
    nav.decide(None)
    assert nav.plans == 2 and np.allclose(nav.tracker.poses[0], truth[0])
