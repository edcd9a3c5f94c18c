"""The sonar in PyBullet: the model's rays -> rayTestBatch -> hits -> 24 ranges.

Cone modes ("rules", "webots") and "ideal": one rayTestBatch call per scan
(split into batches of at most 16383 rays, the most PyBullet takes at once).
The acoustic model ("realistic") casts its level fan and then each
generation of specular bounces (core/sonar/multipath.py) with one call each.
The hit body tells the surface (scene.surface_of; the ground and unknown
bodies count as smooth) and, for the acoustic model, the body's height and,
on a cylinder, the exact radial normal; elsewhere the hit normal comes from
PyBullet. Bodies in `ignore_bodies` (the robot itself) are looked through:
rays that hit one are cast again from just beyond the hit point.
"""
from __future__ import annotations

from itertools import chain
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from bulletnav.core.sonar.analytic import AnalyticSonar  # noqa: F401  (the fast path, same scan())
from bulletnav.core.sonar.echo import reduce_hits
from bulletnav.core.sonar.model import MODES, RayHits, SonarConfig, SonarScan, layout_rays
from bulletnav.core.sonar.multipath import SurfaceHits
from bulletnav.core.sonar.realistic import acoustic_scan
from bulletnav.core.world.model import Box, Cylinder

if TYPE_CHECKING:
    from collections.abc import Iterable

    import numpy.typing as npt
    from pybullet_utils.bullet_client import BulletClient

    from bulletnav.sim.client import Vec3
    from bulletnav.sim.scene import Scene

MAX_BATCH = 16383  # rays per rayTestBatch call
_STEP_THROUGH = 5e-3  # [m] past an ignored body's surface (beyond its 1 mm collision margin)
_MAX_PASSES = 4  # ignored bodies a ray may pass through


class RayResults(NamedTuple):
    """rayTestBatch's answer, one column per field of its raw (id, link, fraction, position, normal) tuples."""
    object_id: npt.NDArray[np.int_]  # (N,) int, -1 on a miss
    link_index: npt.NDArray[np.int_]  # (N,) int
    hit_fraction: npt.NDArray[np.float64]  # (N,) along from -> to, 1.0 on a miss
    hit_position: npt.NDArray[np.float64]  # (N, 3) [m] world
    hit_normal: npt.NDArray[np.float64]  # (N, 3) world, unit


def ray_test_batch(client: BulletClient, origins: npt.NDArray[np.float64], ends: npt.NDArray[np.float64],
                   positions: bool = True) -> RayResults:
    """rayTestBatch over any number of rays, MAX_BATCH at a time, single-threaded (hit_position
    zeros unless `positions`)."""
    raw: list[tuple[int, int, float, Vec3, Vec3]] = []
    for i in range(0, len(origins), MAX_BATCH):
        raw.extend(client.rayTestBatch(origins[i:i + MAX_BATCH].tolist(), ends[i:i + MAX_BATCH].tolist(),
                                       numThreads=1))
    n = len(raw)
    if not n:
        return RayResults(np.zeros(0, int), np.zeros(0, int), np.zeros(0), np.zeros((0, 3)), np.zeros((0, 3)))
    ids, links, frac, pos, normal = zip(*raw, strict=False)
    return RayResults(np.array(ids, int), np.array(links, int), np.array(frac, float),
                      np.fromiter(chain.from_iterable(pos), float, 3 * n).reshape(n, 3) if positions
                      else np.zeros((n, 3)),
                      np.fromiter(chain.from_iterable(normal), float, 3 * n).reshape(n, 3))


def _face_normal(normal: npt.NDArray[np.float64], yaw: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """The box face normal (N, 2) nearest each unit normal (N, 2), boxes turned by yaw (N,) [rad]."""
    c, s = np.cos(yaw), np.sin(yaw)
    lx, ly = c * normal[:, 0] + s * normal[:, 1], c * normal[:, 1] - s * normal[:, 0]
    by_x = np.abs(lx) >= np.abs(ly)
    ux, uy = np.where(by_x, np.sign(lx), 0.0), np.where(by_x, 0.0, np.sign(ly))
    return np.column_stack([c * ux - s * uy, s * ux + c * uy])


class BulletSonar:
    """A rotating sonar in one PyBullet client and scene.

    scan(position_xyz, ref_angle) -> SonarScan: position (3,) [m] of the
    transducer (or (24, 3), one per sector, for a scan read one ping at a time
    while the robot moves: sector k pings k * pings_per_sector * ping_period
    after sector 0), ref_angle [rad] the world direction of the goal; ranges
    (24,) [m], inf = no echo.
    """

    def __init__(self, client: BulletClient, scene: Scene, config: SonarConfig, rng: np.random.Generator,
                 mode: str = "realistic", ignore_bodies: Iterable[int] = ()) -> None:
        if mode not in MODES:
            raise ValueError(f"sonar mode must be one of {MODES}: {mode!r}")
        self.client, self.scene, self.config, self.rng, self.mode = client, scene, config, rng, mode
        self.ignore = frozenset(int(b) for b in ignore_bodies)
        # body id -> smooth, as an array; ids past its end (bodies added later) count as smooth
        top = max(scene.surface_of, default=0) + 2
        self._smooth = np.ones(top, bool)
        self._smooth[[b for b, s in scene.surface_of.items() if s != "smooth"]] = False
        self._height = np.full(top, np.inf)  # [m] body tops (inf: unknown)
        self._axis = np.full((top, 3), np.nan)  # cylinder centre x, y and radius [m] (NaN: no cylinder)
        self._yaw = np.full(top, np.nan)  # box yaw [rad] (NaN: no box)
        for b, obj in scene.object_of.items():
            self._height[b] = obj.size[2] if isinstance(obj, Box) else obj.height
            if isinstance(obj, Cylinder):
                self._axis[b] = (*obj.center, obj.radius)
            elif isinstance(obj, Box):  # a mesh keeps Bullet's triangle normals
                self._yaw[b] = obj.yaw

    def scan(self, position_xyz: npt.ArrayLike, ref_angle: float, with_rays: bool = True) -> SonarScan:
        """24 ranges [m]; rays None unless with_rays (same signature as AnalyticSonar)."""
        if self.mode == "realistic":
            return acoustic_scan(self.config, self.cast_level, position_xyz, ref_angle, self.rng, with_rays)
        layout = layout_rays(self.config, position_xyz, ref_angle, self.mode)
        hits = self.cast(layout.origins, layout.dirs)
        scan = reduce_hits(self.config, layout, hits, self.rng)
        return scan if with_rays else SonarScan(scan.ranges, None)

    def cast(self, origins: npt.NDArray[np.float64], dirs: npt.NDArray[np.float64]) -> RayHits:
        """First hit of each unit ray (N, 3) within max_range, ignored bodies looked through."""
        body, dist, normal = self._first_hits(origins, dirs, np.full(len(dirs), self.config.max_range))
        hit = body >= 0
        smooth = self._smooth[np.minimum(np.where(hit, body, 0), len(self._smooth) - 1)]
        return RayHits(hit, dist, normal, smooth & hit)

    def cast_level(self, origins: npt.NDArray[np.float64], dirs: npt.NDArray[np.float64],
                   reach: npt.NDArray[np.float64]) -> SurfaceHits:
        """The acoustic model's Caster: level rays (N, 3) within reach (N,) [m]."""
        body, dist, normal = self._first_hits(origins, dirs, np.maximum(reach, 1e-6))
        n = len(body)
        flat = normal[:, :2]
        size = np.sqrt(flat[:, 0] ** 2 + flat[:, 1] ** 2)
        rows = np.flatnonzero((body >= 0) & (size > 0.5))  # a face, not a top (a body level with the transducer)
        at = np.minimum(body[rows], len(self._smooth) - 1)
        face = flat[rows] / size[rows, None]
        axis = self._axis[at]
        cyl = np.flatnonzero(~np.isnan(axis[:, 0]))
        if len(cyl):  # the exact radial normal (Bullet's convex cast is a little off on a curve)
            r = rows[cyl]
            radial = origins[r, :2] + dist[r, None] * dirs[r, :2] - axis[cyl, :2]
            face[cyl] = radial / np.maximum(np.linalg.norm(radial, axis=1, keepdims=True), 1e-12)
        box = np.flatnonzero(~np.isnan(self._yaw[at]))
        if len(box):  # a face's normal: near an edge Bullet blends the two faces' normals
            face[box] = _face_normal(face[box], self._yaw[at[box]])
        hit, out_normal = np.zeros(n, bool), np.zeros((n, 2))
        hit[rows], out_normal[rows] = True, face
        out_dist, smooth, height, out_body = np.full(n, np.inf), np.zeros(n, bool), np.zeros(n), np.full(n, -1)
        out_dist[rows], smooth[rows], height[rows], out_body[rows] = dist[rows], self._smooth[at], self._height[at], \
            body[rows]
        return SurfaceHits(hit, out_dist, out_normal, smooth, height, out_body)

    def _first_hits(self, origins: npt.NDArray[np.float64], dirs: npt.NDArray[np.float64],
                    reach: npt.NDArray[np.float64]) -> tuple[npt.NDArray[np.int_], npt.NDArray[np.float64],
                                                             npt.NDArray[np.float64]]:
        """Body (-1: none), distance [m] (inf) and normal of each ray's first hit within reach (N,) [m]."""
        n, max_range = len(dirs), reach
        if not self.ignore:  # one pass
            res = ray_test_batch(self.client, origins, origins + max_range[:, None] * dirs, positions=False)
            hit = res.object_id >= 0
            return res.object_id, np.where(hit, res.hit_fraction * max_range, np.inf), res.hit_normal
        start = np.zeros(n)  # [m] along each ray where the current pass starts
        body = np.full(n, -1)
        dist, normal = np.full(n, np.inf), np.zeros((n, 3))
        todo = np.arange(n)
        for _ in range(_MAX_PASSES):
            o = origins[todo] + start[todo, None] * dirs[todo]
            res = ray_test_batch(self.client, o, origins[todo] + max_range[todo, None] * dirs[todo], positions=False)
            ids, frac = res.object_id, res.hit_fraction
            along = start[todo] + frac * (max_range[todo] - start[todo])
            again = np.isin(ids, list(self.ignore))
            keep = (ids >= 0) & ~again
            body[todo[keep]], dist[todo[keep]] = ids[keep], along[keep]
            normal[todo[keep]] = res.hit_normal[keep]
            start[todo[again]] = along[again] + _STEP_THROUGH
            todo = todo[again]
            if not len(todo):
                break
        return body, dist, normal
