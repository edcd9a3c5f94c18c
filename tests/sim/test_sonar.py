"""The sonar in PyBullet against the analytic oracle, and the rules model's echo effects
(the acoustic model: tests/sim/test_sonar_acoustic.py)."""
import math

import numpy as np
import pytest

from bulletnav.core.geometry import Shapes2D, clearance
from bulletnav.core.sonar.analytic import AnalyticSonar, cast_upright
from bulletnav.core.sonar.model import SonarConfig, layout_rays
from bulletnav.core.sonar.raycast import cast_2d, sector_min_ranges, taller_than
from bulletnav.core.world.model import Box, Cylinder, World
from bulletnav.sim.client import connect
from bulletnav.sim.scene import fresh_scene
from bulletnav.sim.sonar import MAX_BATCH, BulletSonar
from bulletnav.studies import sonar_study as study

ONE_RAY = SonarConfig(rays_h=1, rays_v=1, specular_receive=False, noise_rel=0.0, noise_abs=0.0,
                      dropout=0.0, min_range=0.0)
POS = np.array([*study.SONAR_XY, study.SONAR_HEIGHT])


@pytest.fixture(scope="module")
def client():
    c = connect()
    yield c
    c.disconnect()


def _bullet(client, world, config=SonarConfig(), seed=0, mode="rules", ignore=()):
    scene = fresh_scene(client, world)
    return BulletSonar(client, scene, config, np.random.default_rng(seed), mode, ignore), scene


def _world(boxes=(), cylinders=(), walls=False):
    return World("t", (8.0, 6.0), tuple(boxes), tuple(cylinders), walls=walls)


@pytest.mark.parametrize("incidence, returns", [(20.0, True), (25.0, False)])
def test_critical_angle_exact_with_one_ray(client, incidence, returns):
    world = _world([study.wall_at_incidence(incidence, "smooth")])
    ref = -math.radians(7.5)  # sector 0's ping along +x, meeting the wall 1 m away
    for sonar in (_bullet(client, world, ONE_RAY)[0],
                  AnalyticSonar(Shapes2D.from_world(world), ONE_RAY, np.random.default_rng(0), "rules")):
        r = sonar.scan(POS, ref).ranges[0]
        assert np.isfinite(r) == returns
        if returns:
            assert r == pytest.approx(1.0, abs=1e-3)


def test_corrugated_box_face_on_looks_wider_than_smooth(client):
    widths, _ = study.apparent_widths(client, SonarConfig(), np.random.SeedSequence(1), trials=3, mode="rules")
    true = study.true_widths()
    assert widths["box"]["corrugated"] > widths["box"]["smooth"]
    assert widths["box"]["corrugated"] > true["box"] + 15.0  # wider than it is, by about the beam
    assert widths["cylinder"]["corrugated"] > true["cylinder"]


def test_at_30_deg_smooth_wall_loses_pings_corrugated_keeps_them(client):
    loss = {}
    for seed, surface in enumerate(("smooth", "corrugated")):
        sonar, _ = _bullet(client, _world([study.wall_at_incidence(30.0, surface)]), seed=seed)
        loss[surface] = study.ping_loss(sonar, pings=100)
    assert loss["smooth"] >= 0.9
    assert loss["corrugated"] <= 0.5


def _random_world(rng, low=True):
    boxes, cyls = [], []
    for _ in range(rng.integers(3, 9)):
        h = rng.choice([0.2, 0.5, 0.8]) if low else 0.6
        boxes.append(Box(tuple(rng.uniform(0.5, 7.5, 2)), (*rng.uniform(0.15, 1.2, 2), h),
                         rng.uniform(-math.pi, math.pi), rng.choice(["smooth", "corrugated"])))
    for _ in range(rng.integers(1, 5)):
        cyls.append(Cylinder(tuple(rng.uniform(0.5, 7.5, 2)), rng.uniform(0.08, 0.4),
                             rng.choice([0.2, 0.6]) if low else 0.6))
    return _world(boxes, cyls, walls=bool(rng.integers(2)))


def _free_points(rng, shapes, n):
    pts = rng.uniform([0.2, 0.2], [7.8, 5.8], (4 * n, 2))
    return pts[clearance(shapes, pts) > 0.05][:n]


def test_ideal_sonar_matches_the_analytic_oracle_on_1000_scans(client):
    """Tolerance r d/2 + 1 mm. The level fan (spacing d = 0.25 deg, sector edges
    included) passes within d/2 of each sector's true nearest point and so
    misjudges its range by at most r d/2 (worst at a box corner, see
    core/sonar/raycast.py), <= 6.5 mm at 3 m; Bullet's ray test adds up to 1 mm (its
    collision margin). Exceptions, at most 0.5% of values, all checked: the
    minimum lies on a sector's edge ray that meets a corner or a cylinder at
    grazing incidence, where Bullet's convex ray cast reports the hit early (by
    up to a few cm, measured in test_cast_2d_agrees_with_ray_test_batch)."""
    rng, cfg, errs, outliers, scans = np.random.default_rng(42), SonarConfig(), [], 0, 0
    step = math.radians(15.0) / cfg.ideal_rays_per_sector
    for _ in range(10):
        world = _random_world(rng)
        sonar, _ = _bullet(client, world, cfg, mode="ideal")
        shapes = Shapes2D.from_world(world)
        visible = taller_than(shapes, 0.4)
        for xy in _free_points(rng, shapes, 100):
            ref = rng.uniform(-math.pi, math.pi)
            got = sonar.scan([*xy, 0.4], ref, with_rays=False).ranges
            exact = sector_min_ranges(visible, xy, ref, cfg.max_range)
            both = np.isfinite(got) & np.isfinite(exact)
            err = np.abs(np.where(both, got, 0.0) - np.where(both, exact, 0.0))
            for k in np.flatnonzero(both & (err > exact * step / 2 + 1e-3)):
                assert np.isclose(_edge_ranges(visible, xy, ref, k).min(), exact[k]), (k, got[k], exact[k])
                outliers += 1
            for k in np.flatnonzero(np.isfinite(got) != np.isfinite(exact)):
                _assert_borderline(shapes, xy, ref, k, got[k], exact[k], cfg.max_range)
            errs.append(err[both])
            scans += 1
    err = np.concatenate(errs)
    assert scans == 1000 and len(err) > 10000
    assert outliers <= 0.005 * len(err)
    assert np.median(err) < 1e-4


def _edge_ranges(visible, xy, ref, k):
    """First hits (2,) [m] along sector k's two edge rays."""
    edges = ref + np.radians([15.0 * k, 15.0 * (k + 1)])
    return cast_2d(visible, xy, np.column_stack([np.cos(edges), np.sin(edges)])).distance


def _assert_borderline(shapes, xy, ref, k, got, exact, max_range):
    """One saw something, the other not: an object right at max range, or one that
    only touches the sector's edge (a ray grazing its corner goes either way)."""
    seen = got if np.isfinite(got) else exact
    if seen > max_range - 0.02:
        return
    visible = taller_than(shapes, 0.4)
    if np.isfinite(got):  # Bullet saw it: 2 mrad wider, the oracle sees it too
        wider = min(sector_min_ranges(visible, xy, ref + e, max_range + 0.1)[k] for e in (-2e-3, 2e-3))
        assert wider <= seen + 0.02, (k, got, exact, wider)
    else:  # the oracle saw it: its minimum lies on an edge ray of the sector
        assert np.isclose(_edge_ranges(visible, xy, ref, k).min(), exact), (k, got, exact)


def _incidence_2d(d2, normal):
    return np.degrees(np.arccos(np.clip(-np.sum(d2 * normal, axis=1), -1.0, 1.0)))


def _corner_distance(shapes, points, index):
    """Distance [m] from each hit point to the nearest corner of the box it hit."""
    from bulletnav.core.geometry import _box_corners
    corners = np.array([_box_corners(shapes, i) for i in range(shapes.n_boxes)])
    return np.linalg.norm(points[:, None, :] - corners[index], axis=2).min(axis=1)


def test_cast_2d_agrees_with_ray_test_batch(client):
    """Boxes within 1 mm (Bullet's 1 mm collision margin) wherever a ray meets a face
    at most 75 deg off its normal and 1 cm or more from a corner; Bullet's convex
    ray cast is off by up to ~1.5 cm at corners and grazing, bounded here too.
    Cylinders (Bullet's convex cast on a curved surface): 1.5 mm up to 60 deg,
    5 mm up to 80 deg, 2 cm at grazing."""
    rng = np.random.default_rng(7)
    for _ in range(5):
        world = _random_world(rng, low=False)
        sonar, scene = _bullet(client, world)
        shapes = Shapes2D.from_world(world)
        body_index = {b: i for i, b in enumerate(scene.obstacle_ids)}  # boxes (walls last), then cylinders
        o = np.repeat(_free_points(rng, shapes, 40), 50, axis=0)
        a = rng.uniform(-math.pi, math.pi, len(o))
        d2 = np.column_stack([np.cos(a), np.sin(a)])
        ours = cast_2d(shapes, o, d2, 3.0)
        pb = sonar.cast(np.column_stack([o, np.full(len(o), 0.3)]), np.column_stack([d2, np.zeros(len(o))]))
        agree = np.isfinite(ours.distance) == pb.hit
        assert agree.mean() > 0.995  # rays grazing a silhouette may go either way
        both = agree & pb.hit
        idx = np.array([body_index.get(b, -1) for b in _hit_bodies(sonar, o, d2)])
        assert np.mean(idx[both] == ours.index[both]) > 0.995
        same = both & (idx == ours.index)
        err = np.abs(np.where(same, pb.distance - np.where(same, ours.distance, 0.0), 0.0))
        inc = _incidence_2d(d2, ours.normal)
        box = same & (ours.index < shapes.n_boxes)
        pts = o + np.where(box, ours.distance, 0.0)[:, None] * d2
        tame = box & (inc <= 75) & (_corner_distance(shapes, pts, np.where(box, ours.index, 0)) >= 0.01)
        assert tame.sum() > 0.7 * box.sum()
        assert err[tame].max() < 1e-3 and err[box].max() < 0.015
        cyl = same & (ours.index >= shapes.n_boxes)
        for limit, tol in ((60, 1.5e-3), (80, 5e-3), (90, 0.02)):
            assert err[cyl & (inc <= limit)].max(initial=0.0) < tol
        assert np.allclose(pb.normal[tame, :2], ours.normal[tame], atol=1e-3)
        assert np.array_equal(pb.smooth[same], ours.smooth[same])


def _hit_bodies(sonar, o, d2):
    from bulletnav.sim.sonar import ray_test_batch
    start = np.column_stack([o, np.full(len(o), 0.3)])
    return ray_test_batch(sonar.client, start, start + 3.0 * np.column_stack([d2, np.zeros(len(o))])).object_id


def test_rules_analytic_path_equals_bullet(client):
    """The cone rays (floor, box tops, low objects) cast analytically agree with
    rayTestBatch: 99% of hits within 3 mm (the rest graze an edge and go on to
    something behind), and the scans built from them agree sector by sector."""
    rng, close, hits, normals, sectors, same_sectors = np.random.default_rng(11), 0, 0, 0, 0, 0
    for _ in range(4):
        world = _random_world(rng)
        sonar, _ = _bullet(client, world, seed=3)
        shapes = Shapes2D.from_world(world)
        fast = AnalyticSonar(shapes, SonarConfig(), np.random.default_rng(3), "rules")
        for xy in _free_points(rng, shapes, 10):
            lay = layout_rays(SonarConfig(), [*xy, 0.4], 0.3)
            pb, ours = sonar.cast(lay.origins, lay.dirs), cast_upright(shapes, lay.origins, lay.dirs, 3.0)
            assert np.mean(pb.hit == ours.hit) > 0.99
            both = pb.hit & ours.hit
            gap = np.where(both, pb.distance, 0.0) - np.where(both, ours.distance, 0.0)
            ok = both & (np.abs(gap) < 3e-3)
            assert np.array_equal(pb.smooth[ok], ours.smooth[ok])
            # a ray right on an edge or corner (box top, floor line, vertical corner) may take either face
            normals += np.all(np.abs(pb.normal[ok] - ours.normal[ok]) < 0.02, axis=1).sum()
            close, hits = close + ok.sum(), hits + both.sum()
            a, b = sonar.scan([*xy, 0.4], 0.3).ranges, fast.scan([*xy, 0.4], 0.3).ranges
            with np.errstate(invalid="ignore"):
                same = (np.isinf(a) & np.isinf(b)) | (np.abs(a - b) < 3e-3)
            sectors, same_sectors = sectors + 24, same_sectors + same.sum()
    assert close >= 0.99 * hits and hits > 5000 and normals >= 0.99 * close
    assert same_sectors >= 0.95 * sectors  # a corrugated draw may flip on a last-digit normal


def test_ignored_bodies_are_looked_through(client):
    world = _world([Box((3.0, 3.0), (0.2, 0.2, 0.5)), Box((4.0, 3.0), (0.2, 0.6, 0.5))])
    sonar, scene = _bullet(client, world, ONE_RAY)
    near = next(b for b, obj in scene.object_of.items() if obj.center == (3.0, 3.0))
    ref = -math.radians(7.5)
    assert sonar.scan(POS, ref).ranges[0] == pytest.approx(0.9, abs=1e-3)
    sonar.ignore = frozenset([near])
    assert sonar.scan(POS, ref).ranges[0] == pytest.approx(1.9, abs=1e-3)


def test_batches_split_beyond_16383_rays(client):
    cfg = SonarConfig(ideal_rays_per_sector=700)
    world = _world([Box((4.0, 3.0), (0.4, 0.6, 0.5), 0.4)], [Cylinder((1.0, 1.5), 0.2, 0.6)], walls=True)
    sonar, _ = _bullet(client, world, cfg, mode="ideal")
    assert MAX_BATCH < 24 * 700
    pos = np.array([2.2, 2.7, 0.4])  # no wall exactly at max range
    scan = sonar.scan(pos, 0.1)
    exact = sector_min_ranges(Shapes2D.from_world(world), pos[:2], 0.1, cfg.max_range)
    fin = np.isfinite(exact)
    assert np.array_equal(np.isfinite(scan.ranges), fin)
    assert np.allclose(scan.ranges[fin], exact[fin], atol=1e-3)
    assert len(scan.rays.origins) == 24 * 700


def test_one_ping_at_a_time_while_moving(client):
    world = _world([Box((4.0, 3.0), (0.2, 4.0, 0.5))])
    sonar, _ = _bullet(client, world, ONE_RAY)
    cfg = ONE_RAY
    speed = 0.3  # [m/s] towards the wall
    t = np.arange(24) * cfg.pings_per_sector * cfg.ping_period  # [s] each sector's ping, one at a time
    pos = np.column_stack([study.SONAR_XY[0] + speed * t, np.full(24, 3.0), np.full(24, 0.4)])
    ref = -math.radians(7.5)
    r = sonar.scan(pos, ref).ranges
    assert r[0] == pytest.approx(1.9, abs=1e-3)
    assert r[1] == pytest.approx((1.9 - speed * t[1]) / math.cos(math.radians(15)), abs=1e-3)
