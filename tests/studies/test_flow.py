"""Lines of motion: trap geometry on hand-made flows, and Fig. 6 on the Fig. 5(d)-like world."""
import math
from pathlib import Path

import numpy as np
import pytest

from bulletnav.core.world.loader import load_world
from bulletnav.studies.flow import compute_flow, count_regions, facing_pairs

FIG5D = load_world(Path(__file__).parents[1] / "fixtures" / "fig5d.toml")


def test_converging_neighbours_face_each_other_diverging_ones_do_not():
    flow = np.zeros((3, 4))
    flow[:, 2:] = math.pi  # left half goes +x, right half goes -x: they meet between columns 1 and 2
    pairs = list(facing_pairs(flow))
    assert pairs and all({p[1], q[1]} == {1, 2} for p, q in pairs)
    assert not list(facing_pairs(np.where(flow == 0, math.pi, 0.0)))  # split apart: no trap
    assert not list(facing_pairs(np.where(np.arange(4) < 2, math.pi / 2, -math.pi / 2)[None].repeat(3, 0)))  # shear


def test_regions_are_eight_connected_components():
    m = np.zeros((5, 5), bool)
    m[0, 0] = m[1, 1] = True  # diagonal: one region
    m[4, 4] = True
    assert count_regions(m) == 2


@pytest.fixture(scope="module")
def flows():
    return {nav: compute_flow(FIG5D, FIG5D.tasks[0].goal, nav, spacing=0.3) for nav in ("reactive", "context")}


def test_reactive_net_is_trapped_in_front_of_the_wide_object_context_net_is_not(flows):
    reactive, context = flows["reactive"], flows["context"]
    assert reactive.regions >= 1 and reactive.trap.sum() >= 2
    assert context.trap.sum() < reactive.trap.sum()
    # the reactive traps lie on the start side, and most of them in front, of the 2.6 m wide box
    # (x = 3.8..4.2, y = 1.7..4.3); the net remade in fixed-order arithmetic (2026-12-25) has
    # 6 of its 8 trap cells there and 2 more by the start
    gx, gy = np.meshgrid(reactive.xs, reactive.ys)
    in_front = (gx < 3.8) & (np.abs(gy - 3.0) < 1.6)
    assert np.all(gx[reactive.trap] < 3.8) and (reactive.trap & in_front).sum() > reactive.trap.sum() / 2
    # memoryless: every facing pair of the reactive net is a trap
    assert np.array_equal(reactive.trap, reactive.facing)


def test_flow_away_from_objects_heads_for_the_goal(flows):
    f = flows["reactive"]
    j, i = np.argmin(np.abs(f.ys - 0.2)), np.argmin(np.abs(f.xs - 6.6))  # open floor below the goal
    goal_dir = math.atan2(3.0 - f.ys[j], 7.0 - f.xs[i])
    assert abs(math.remainder(f.direction[j, i] - goal_dir, 2 * math.pi)) < math.radians(31)
    assert np.isnan(f.direction[np.argmin(np.abs(f.ys - 3.0)), np.argmin(np.abs(f.xs - 4.0))])  # in the box


def test_the_rig_sees_the_exact_sector_minima_the_flow_was_drawn_with():
    from bulletnav.core.geometry import Shapes2D, wrap_angle
    from bulletnav.core.sonar.raycast import sector_min_ranges, taller_than
    from bulletnav.studies.flow import observe_at, point_rig
    rig, visible = point_rig(FIG5D), taller_than(Shapes2D.from_world(FIG5D), 0.4)
    goal = FIG5D.tasks[0].goal
    for xy, heading in (((1.0, 1.5), 0.3), ((3.3, 3.1), -2.0), ((6.2, 0.4), 3.1)):
        obs = observe_at(rig, xy, heading, goal)
        gamma = math.atan2(goal[1] - xy[1], goal[0] - xy[0])  # the ring on the goal direction
        assert obs.ranges.tobytes() == sector_min_ranges(visible, np.asarray(xy, float), gamma, 3.0).tobytes()
        assert obs.goal_bearing == float(wrap_angle(gamma - heading)) and tuple(obs.pose) == (*xy, heading)
