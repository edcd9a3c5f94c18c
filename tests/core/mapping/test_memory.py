"""Memory ranges read from the occupancy grid: closed-form cases, and the map of a scan."""
import math

import numpy as np
import pytest

from bulletnav.core.interfaces import N_SECTORS, SECTOR_WIDTH
from bulletnav.core.mapping.grid import GridConfig, OccupancyGrid
from bulletnav.core.mapping.inverse import SectorModel, update_scan
from bulletnav.core.mapping.memory import MEMORY_RANGE, memory_ranges

SENSOR = (0.05, 0.05)  # on a cell centre of the grid below (centres on 0.05 + 0.1 k)


def grid_with(cells: list[tuple[float, float]]) -> OccupancyGrid:
    """A 6 m x 6 m grid of 0.1 m cells from (-3, -3) with the cells holding these points occupied."""
    grid = OccupancyGrid(GridConfig(), (-3.0, -3.0), (60, 60))
    for xy in cells:
        grid.logodds[grid.cell_of(xy)] = grid.config.l_max
    return grid


def test_one_occupied_cell_is_read_in_its_sector_at_its_centre_distance():
    # the cell centre (1.25, 0.55) is (1.2, 0.5) from the sensor: 1.3 m away at 22.6 deg,
    # 17.6 deg from gamma = 5 deg: sector 1 ([15, 30) deg)
    grid = grid_with([(1.25, 0.55)])
    out = memory_ranges(grid, SENSOR, math.radians(5.0))
    k = 1
    assert out.shape == (N_SECTORS,) and math.isclose(out[k], 1.3)
    assert np.all(np.isinf(np.delete(out, k)))


def test_the_nearest_cell_of_a_sector_wins_and_reach_cuts():
    # three cells straight ahead (sector 0 centred on +x), and one behind at 2.5 m
    grid = grid_with([(2.05, 0.05), (0.85, 0.05), (1.55, 0.05), (-2.45, 0.05)])
    gamma = -SECTOR_WIDTH / 2
    out = memory_ranges(grid, SENSOR, gamma)
    assert math.isclose(out[0], 0.8) and math.isclose(out[12], 2.5)
    near = memory_ranges(grid, SENSOR, gamma, reach=2.0)
    assert math.isclose(near[0], 0.8) and math.isinf(near[12])


def test_sectors_turn_with_the_goal_direction():
    grid = grid_with([(0.05, 1.05)])  # 1 m along world +y
    for k in range(N_SECTORS):  # sector k centred on +y when gamma = 90 deg - (k + 1/2) 15 deg
        out = memory_ranges(grid, SENSOR, math.pi / 2 - (k + 0.5) * SECTOR_WIDTH)
        assert math.isclose(out[k], 1.0) and np.isinf(out).sum() == N_SECTORS - 1


def test_an_empty_or_unknown_map_reads_inf_and_reach_is_checked():
    grid = grid_with([])
    grid.logodds[:] = grid.config.occupied  # at the threshold, not above: not an obstacle
    assert np.all(np.isinf(memory_ranges(grid, SENSOR, 0.0)))
    with pytest.raises(ValueError, match="reach"):
        memory_ranges(grid, SENSOR, 0.0, reach=math.inf)


def test_a_mapped_echo_reads_back_at_its_range():
    """A scan with one echo at 1.5 m in sector 3: the occupied arc comes back in sector 3,
    within half the arc's depth (plus half a cell's diagonal) of the range."""
    grid = grid_with([])
    ranges = np.full(N_SECTORS, np.inf)
    ranges[3] = 1.5
    model = SectorModel()
    for _ in range(2):  # two readings: above the obstacle threshold
        update_scan(grid, SENSOR, 0.0, ranges, model)
    out = memory_ranges(grid, SENSOR, 0.0)
    assert abs(out[3] - 1.5) <= model.depth / 2 + 0.0708
    assert np.all(np.isinf(np.delete(out, 3))) and model.max_range == MEMORY_RANGE
