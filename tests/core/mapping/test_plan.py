"""Weighted 8-connected A*: known shortest lengths, costs, blocked cells; the cost grid."""
import math

import numpy as np
import pytest

from bulletnav.core.mapping.plan import (
    SQRT2,
    CostConfig,
    astar,
    cost_grid,
    obstacle_distance,
    open_disc,
    path_cost,
    shortcut,
)


def test_free_grid_diagonal_and_straight_lengths():
    free = np.ones((10, 6))
    path = astar(free, (0, 0), (9, 5), 0.1)
    assert path is not None
    assert path.cost == pytest.approx(0.1 * (5 * SQRT2 + 4))  # octile distance
    assert tuple(path.cells[0]) == (0, 0) and tuple(path.cells[-1]) == (9, 5)
    assert np.all(np.abs(np.diff(path.cells, axis=0)).max(axis=1) == 1)  # 8-connected moves
    assert astar(free, (3, 3), (3, 3), 0.1).cost == 0.0


def test_boolean_grid_is_the_cost_1_inf_case_round_a_wall():
    # a wall at row 3, columns 0..5, in a 7 x 7 grid: (0, 0) -> (6, 0) goes round its end at column 6
    cost = np.ones((7, 7))
    cost[3, :6] = math.inf
    path = astar(cost, (0, 0), (6, 0), 1.0)
    assert path is not None
    # no corner cutting past (3, 5): (0, 0) -> (2, 6) is octile 4 + 2 sqrt2, then straight
    # through (3, 6) to (4, 6), then 4 + 2 sqrt2 again to (6, 0)
    assert path.cost == pytest.approx(2 * (2 * SQRT2 + 4) + 2)
    assert all(np.isfinite(cost[i, j]) for i, j in path.cells)
    cut = astar(cost, (0, 0), (6, 0), 1.0, cut_corners=True)
    assert cut is not None and cut.cost < path.cost  # diagonal past the wall's end


def test_costs_steer_the_path_and_blocked_ends_give_none():
    cost = np.ones((5, 9))
    cost[1:4, 2:7] = 5.0  # an expensive patch in the middle row band
    path = astar(cost, (2, 0), (2, 8), 1.0)
    assert path is not None and path.cost < 8 * 5.0
    assert path.cost == pytest.approx(path_cost(cost, path.cells, 1.0))
    assert not any(1 <= i <= 3 and 2 <= j <= 6 for i, j in path.cells)  # round the patch
    walled = np.ones((5, 5))
    walled[2, :] = math.inf
    assert astar(walled, (0, 0), (4, 4), 1.0) is None
    assert astar(walled, (2, 0), (4, 4), 1.0) is None  # start blocked
    with pytest.raises(ValueError):
        astar(np.zeros((3, 3)), (0, 0), (2, 2), 1.0)


def test_cost_grid_inflates_by_the_radius_and_opens_round_the_robot():
    occupied = np.zeros((21, 21), bool)
    occupied[10, 10] = True
    dist = obstacle_distance(occupied, 0.1, 0.5)
    assert dist[10, 10] == 0.0 and dist[13, 14] == pytest.approx(0.5) and dist[0, 0] == math.inf
    p = np.where(occupied, 0.9, 0.5)
    cost = cost_grid(p, occupied, 0.1, CostConfig(radius=0.3, band=0.2, band_cost=6.0, uncertain_cost=0.2))
    assert math.isinf(cost[10, 12]) and math.isinf(cost[12, 12])  # 0.2, 0.28 m away: blocked
    assert cost[10, 13] == pytest.approx(1.1 + 6.0)  # on the band's inner edge
    assert cost[10, 16] == pytest.approx(1.1)  # beyond the band: 1 + 0.2 x 0.5
    opened = open_disc(cost, occupied, (10, 12), 2.0, 20.0)
    assert opened[10, 12] == 20.0 and math.isinf(opened[10, 10])  # the obstacle itself stays


def test_obstacle_distance_is_the_brute_force_minimum_on_any_grid():
    rng = np.random.default_rng(3)
    for shape, reach in [((4, 3), 2.0), ((30, 17), 0.55), ((1, 9), 0.3)]:  # reach beyond the grid too
        occupied = rng.random(shape) < 0.15
        occupied[0, 0] = True
        cells = np.argwhere(occupied)
        ii, jj = np.indices(shape)
        brute = np.min(np.hypot(ii[..., None] - cells[:, 0], jj[..., None] - cells[:, 1]), axis=-1) * 0.1
        brute[brute > reach] = math.inf
        assert np.allclose(obstacle_distance(occupied, 0.1, reach), brute, rtol=0, atol=1e-12)
    assert np.isinf(obstacle_distance(np.zeros((3, 3), bool), 0.1, 1.0)).all()


def test_shortcut_keeps_the_corners_and_never_crosses_dearer_cells():
    free = np.ones((12, 12))
    path = astar(free, (0, 0), (11, 7), 1.0)
    assert path is not None
    assert shortcut(free, path.cells).tolist() == [0, len(path.cells) - 1]  # open floor: one straight line
    cost = np.ones((12, 12))
    cost[3:9, 4] = math.inf  # a wall in column 4 from row 3 to 8
    path = astar(cost, (5, 0), (5, 11), 1.0)
    corners = path.cells[shortcut(cost, path.cells)]
    assert len(corners) >= 3 and tuple(corners[0]) == (5, 0) and tuple(corners[-1]) == (5, 11)
    for a, b in zip(corners[:-1], corners[1:], strict=True):
        t = np.linspace(0, 1, 50)[:, None]
        ij = np.rint(a + t * (b - a)).astype(int)
        assert np.all(np.isfinite(cost[ij[:, 0], ij[:, 1]]))
