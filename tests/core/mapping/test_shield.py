"""The sonar-map safety shield's arithmetic (core/mapping/shield.py), in closed-form cases."""
import math

import numpy as np
import pytest

from bulletnav.core.geometry import Pose2
from bulletnav.core.interfaces import N_SECTORS, SECTOR_WIDTH, STEER_ANGLES
from bulletnav.core.mapping.grid import GridConfig, OccupancyGrid
from bulletnav.core.mapping.inverse import SectorModel
from bulletnav.core.mapping.shield import (
    ShieldConfig,
    choose,
    echo_points,
    free_lengths,
    map_points,
    nearby,
    turning_room,
)
from bulletnav.core.robot.kinematics import TricycleParams

BODY = TricycleParams()
CFG = ShieldConfig()
ROOMY = ShieldConfig(escape=1.26)  # with the U-turn check
HERE = Pose2(0.0, 0.0, 0.0)  # rear axle at the origin, heading +x: footprint centre at x = 0.2
STRAIGHT = int(np.argmin(np.abs(STEER_ANGLES)))
BY_STRAIGHTNESS = np.argsort(np.abs(STEER_ANGLES), kind="stable")  # straight first, then 15, 30, 45 deg


def wall(x: float, half: float = 0.3) -> np.ndarray:
    """Points of a wall across the heading at x [m], |y| <= half, every 2 cm."""
    y = np.arange(-half, half + 1e-9, 0.02)
    return np.stack([np.full_like(y, x), y], axis=-1)


def test_an_empty_map_never_vetoes():
    free = free_lengths(HERE, BODY, np.zeros((0, 2)), CFG)
    room = turning_room(HERE, BODY, np.zeros((0, 2)), ROOMY)
    assert np.allclose(free, CFG.horizon) and np.allclose(room, ROOMY.escape)
    for first in range(len(STEER_ANGLES)):
        order = np.roll(np.arange(len(STEER_ANGLES)), -first)
        assert choose(order, free, room, CFG.horizon, CFG) == first


def test_a_wall_cell_ahead_vetoes_the_straight_arc_and_keeps_a_turning_one():
    # a short wall 0.8 m ahead of the footprint centre: the front edge (0.465 m ahead of the
    # axle) plus the margin meets it after 1.0 - 0.465 - 0.05 = 0.485 m, within the horizon
    points = nearby(wall(1.0, 0.15), HERE, BODY)
    free = free_lengths(HERE, BODY, points, CFG)
    assert free[STRAIGHT] == pytest.approx(0.48)  # 8 clear steps of 0.06 m
    assert free[0] == pytest.approx(CFG.horizon) and free[-1] == pytest.approx(CFG.horizon)  # full lock
    room = turning_room(HERE, BODY, points, CFG)
    chosen = choose(BY_STRAIGHTNESS, free, room, CFG.horizon, CFG)
    assert chosen is not None and chosen != STRAIGHT and free[chosen] == pytest.approx(CFG.horizon)


def test_the_best_ranked_clear_arc_wins_not_the_straightest():
    points = nearby(wall(1.0, 0.15), HERE, BODY)
    free, room = free_lengths(HERE, BODY, points, CFG), turning_room(HERE, BODY, points, CFG)
    order = np.array([STRAIGHT, 6, 0, 5, 1, 4, 2])  # the net: straight, then full lock left
    assert choose(order, free, room, CFG.horizon, CFG) == 6


def test_all_arcs_blocked_means_stop():
    a = np.linspace(0, 2 * math.pi, 180, endpoint=False)
    ring = np.stack([0.2 + 0.36 * np.cos(a), 0.36 * np.sin(a)], axis=-1)  # round the footprint centre
    points = nearby(ring, HERE, BODY)
    assert len(points) == len(ring)  # all outside the footprint
    free = free_lengths(HERE, BODY, points, CFG)
    assert np.all(free == 0)
    assert choose(np.arange(7), free, turning_room(HERE, BODY, points, CFG), CFG.horizon, CFG) is None


def test_points_inside_the_footprint_are_ignored_as_phantoms():
    inside = np.array([[0.2, 0.0], [0.4, 0.2], [-0.05, -0.2]])
    assert len(nearby(inside, HERE, BODY)) == 0
    assert len(nearby(np.array([[0.5, 0.0]]), HERE, BODY)) == 1


def test_a_goal_nearer_than_the_wall_needs_no_veto():
    points = nearby(wall(1.0, 0.15), HERE, BODY)
    free, room = free_lengths(HERE, BODY, points, CFG), turning_room(HERE, BODY, points, CFG)
    # the wall is 0.485 m on: a goal 0.4 m ahead is reached before it, so straight stays
    assert choose(np.array([STRAIGHT, 0, 1, 2, 4, 5, 6]), free, room, 0.4, CFG) == STRAIGHT


def test_no_room_to_turn_back_still_keeps_an_arc_clear_for_the_horizon():
    # a corridor 1.2 m wide: no U-turn fits anywhere, so every arc lacks room; a wall closes it
    # 1.6 m ahead. The full-lock arcs meet the side walls; a near-straight one is chosen.
    x = np.arange(-0.5, 2.5, 0.02)
    points = nearby(np.concatenate([np.stack([x, np.full_like(x, 0.6)], -1),
                                    np.stack([x, np.full_like(x, -0.6)], -1), wall(2.0, 0.6)]), HERE, BODY)
    free, room = free_lengths(HERE, BODY, points, ROOMY), turning_room(HERE, BODY, points, ROOMY)
    assert np.all(room < ROOMY.escape) and free[STRAIGHT] == pytest.approx(ROOMY.horizon)
    chosen = choose(np.arange(7), free, room, ROOMY.horizon, ROOMY)
    assert chosen is not None and free[chosen] == pytest.approx(ROOMY.horizon) and abs(chosen - STRAIGHT) <= 1


def test_echo_points_lie_on_the_sector_arc():
    ranges = np.full(N_SECTORS, np.inf)
    ranges[3] = 1.0
    pts = echo_points((0.0, 0.0), 0.5, ranges, SectorModel())
    assert pts.shape == (5, 2) and np.allclose(np.hypot(*pts.T), 1.0)
    bearing = np.arctan2(pts[:, 1], pts[:, 0]) - 0.5
    assert np.all((bearing > 3 * SECTOR_WIDTH) & (bearing < 4 * SECTOR_WIDTH))
    assert echo_points((0.0, 0.0), 0.0, np.full(N_SECTORS, np.inf), SectorModel()).shape == (0, 2)


def test_map_points_are_the_occupied_cells_near_the_robot():
    grid = OccupancyGrid(GridConfig(), (0.0, 0.0), (40, 40))
    grid.logodds[30, 20] = 3.0  # (3.05, 2.05)
    grid.logodds[5, 5] = 3.0  # (0.55, 0.55): farther than the window
    assert np.allclose(map_points(grid, (2.5, 2.0), 1.0), [[3.05, 2.05]])


@pytest.mark.parametrize("bad", [dict(horizon=0.0), dict(margin=-0.1), dict(stop_length=2.0),
                                 dict(commit=0.0), dict(escape=-1.0), dict(horizon=math.nan)])
def test_bad_config_raises(bad):
    with pytest.raises(ValueError):
        ShieldConfig(**bad)
