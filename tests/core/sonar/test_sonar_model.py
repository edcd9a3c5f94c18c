"""The pure sonar model: layout, timing, echo rules on hand-made hits, determinism."""
import math

import numpy as np
import pytest

from bulletnav.core.sonar.echo import incidence, reduce_hits
from bulletnav.core.sonar.model import RayHits, SonarConfig, layout_rays

QUIET = dict(noise_rel=0.0, noise_abs=0.0, dropout=0.0, min_range=0.0)


def test_a_3m_ping_takes_17_5_ms():
    assert SonarConfig().ping_period == pytest.approx(0.0175, abs=1e-4)


@pytest.mark.parametrize("bad", [dict(half_angle=-0.1), dict(rays_h=0), dict(min_range=4.0),
                                 dict(dropout=1.5), dict(noise_rel=-1.0), dict(max_range=math.inf)])
def test_config_rejects_bad_values(bad):
    with pytest.raises(ValueError):
        SonarConfig(**bad)


def test_rules_layout_cone_around_sector_centres():
    cfg = SonarConfig(rays_h=5, rays_v=3, pings_per_sector=2)
    lay = layout_rays(cfg, [1.0, 2.0, 0.4], ref_angle=0.5)
    assert len(lay.dirs) == 24 * 2 * 15 and np.allclose(np.linalg.norm(lay.dirs, axis=1), 1.0)
    assert lay.axis[0] == pytest.approx(0.5 + math.radians(3.75))
    az = np.arctan2(lay.dirs[:, 1], lay.dirs[:, 0])
    off = (az - lay.axis + np.pi) % (2 * np.pi) - np.pi
    assert np.abs(off).max() == pytest.approx(cfg.half_angle)
    assert np.arcsin(lay.dirs[:, 2]).max() == pytest.approx(cfg.vertical_half_angle)
    assert np.array_equal(np.bincount(lay.sector), np.full(24, 30))
    assert np.allclose(lay.ends, lay.origins + 3.0 * lay.dirs)


def test_moving_scan_takes_one_position_per_sector():
    pos = np.column_stack([np.arange(24.0), np.zeros(24), np.full(24, 0.4)])
    lay = layout_rays(SonarConfig(), pos, 0.0)
    assert np.allclose(lay.origins[:, 0], lay.sector)
    with pytest.raises(ValueError):
        layout_rays(SonarConfig(), np.zeros((5, 3)), 0.0)


def _wall_hits(lay, normal, dist=1.0, smooth=True):
    n = len(lay.dirs)
    return RayHits(np.ones(n, bool), np.full(n, dist), np.tile(normal, (n, 1)), np.full(n, smooth))


def test_one_ray_critical_angle_exact():
    cfg = SonarConfig(rays_h=1, rays_v=1, specular_receive=False, **QUIET)
    for inc_deg, expect in ((20.0, True), (22.4, True), (22.6, False), (25.0, False)):
        lay = layout_rays(cfg, [0, 0, 0.4], math.radians(inc_deg - 7.5))
        scan = reduce_hits(cfg, lay, _wall_hits(lay, [-1.0, 0.0, 0.0]), np.random.default_rng(0))
        assert np.isfinite(scan.ranges[0]) == expect, inc_deg


def test_incidence_and_blanking_and_max_range():
    d = np.array([[1.0, 0.0, 0.0]])
    assert incidence(d, np.array([[-1.0, 0.0, 0.0]]))[0] == pytest.approx(0.0)
    cfg = SonarConfig(rays_h=1, rays_v=1, **{**QUIET, "min_range": 0.2})
    lay = layout_rays(cfg, [0, 0, 0.4], math.radians(-7.5))
    rng = np.random.default_rng(0)
    assert math.isinf(reduce_hits(cfg, lay, _wall_hits(lay, [-1, 0, 0], 0.1), rng).ranges[0])
    assert reduce_hits(cfg, lay, _wall_hits(lay, [-1, 0, 0], 0.5), rng).ranges[0] == pytest.approx(0.5)


def test_corrugated_probability_falls_with_incidence_and_stops_near_grazing():
    cfg = SonarConfig(rays_h=1, rays_v=1, **QUIET)
    rng = np.random.default_rng(3)
    seen = {}
    for inc_deg in (0.0, 60.0, 80.0, 87.0):
        lay = layout_rays(cfg, [0, 0, 0.4], math.radians(inc_deg - 7.5))
        hits = _wall_hits(lay, [-1.0, 0.0, 0.0], smooth=False)
        seen[inc_deg] = np.mean([np.isfinite(reduce_hits(cfg, lay, hits, rng).ranges[0]) for _ in range(400)])
    assert seen[0.0] == 1.0 and seen[0.0] > seen[60.0] > seen[80.0] > 0 and seen[87.0] == 0.0
    assert seen[60.0] == pytest.approx(0.5, abs=0.08)


def test_noise_and_dropout_deterministic_for_a_seed():
    cfg = SonarConfig(dropout=0.3)
    lay = layout_rays(cfg, [0, 0, 0.4], 0.0)
    hits = _wall_hits(lay, [-1.0, 0.0, 0.0], smooth=False)
    a = reduce_hits(cfg, lay, hits, np.random.default_rng(5)).ranges
    b = reduce_hits(cfg, lay, hits, np.random.default_rng(5)).ranges
    assert np.array_equal(a, b)
    finite = a[np.isfinite(a)]
    assert 0 < np.sum(np.isinf(a)) < 24 and np.all(np.abs(finite - 1.0) < 0.1) and np.std(finite) > 0


def test_ideal_fan_takes_sector_minimum_including_upper_edge():
    cfg = SonarConfig(ideal_rays_per_sector=4)
    lay = layout_rays(cfg, [0, 0, 0.4], 0.0, "ideal")
    assert len(lay.dirs) == 96 and np.allclose(lay.dirs[:, 2], 0.0)
    dist = np.full(96, 2.0)
    dist[4] = 1.0  # first ray of sector 1 = upper edge of sector 0
    hits = RayHits(np.ones(96, bool), dist, np.tile([-1.0, 0, 0], (96, 1)), np.zeros(96, bool))
    r = reduce_hits(cfg, lay, hits, np.random.default_rng(0)).ranges
    assert r[0] == 1.0 and r[1] == 1.0 and r[2] == 2.0


def _scene(rng):
    from bulletnav.core.geometry import Shapes2D
    from bulletnav.core.world.model import Box, Cylinder, World
    boxes = tuple(Box(tuple(rng.uniform(0, 6, 2)), (*rng.uniform(0.1, 1.0, 2), rng.choice([0.2, 0.5])),
                      rng.uniform(-3, 3), rng.choice(["smooth", "corrugated"])) for _ in range(6))
    cyls = tuple(Cylinder(tuple(rng.uniform(0, 6, 2)), rng.uniform(0.05, 0.4), rng.choice([0.2, 0.6]))
                 for _ in range(4))
    return Shapes2D.from_world(World("t", (6.0, 6.0), boxes, cyls, walls=True))


def test_one_origin_cast_equals_ray_by_ray_cast():
    from bulletnav.core.geometry import clearance
    from bulletnav.core.sonar.analytic import AnalyticSonar, cast_upright
    rng = np.random.default_rng(4)
    cfg = SonarConfig()
    n = 0
    for _ in range(20):
        shapes = _scene(rng)
        xy = rng.uniform(0.2, 5.8, 2)
        if clearance(shapes, xy[None])[0] < 0.05:
            continue
        pos = np.array([*xy, 0.4])
        lay = layout_rays(cfg, pos, 0.7)
        sonar = AnalyticSonar(shapes, cfg, np.random.default_rng(0), "rules")
        fast, slow = sonar._cast(lay, pos), cast_upright(shapes, lay.origins, lay.dirs, cfg.max_range)
        assert np.array_equal(fast.hit, slow.hit) and np.array_equal(fast.smooth, slow.smooth)
        assert np.allclose(fast.distance[fast.hit], slow.distance[slow.hit], atol=1e-9)
        assert np.mean(np.all(np.abs(fast.normal - slow.normal) < 1e-6, axis=1)) > 0.995  # edge rays
        n += 1
    assert n >= 10
