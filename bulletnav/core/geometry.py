"""Plane geometry shared by every layer: angles, poses, the world's footprints.

Shapes2D packs a World's boxes (walls included), cylinders and mesh obstacles
into arrays so that distance and overlap tests are vectorised. A mesh enters
twice: its outline at the sonar plane as polygon edges (any shape, holes and
several loops included: inside is decided by the even-odd rule), and its
triangles, for the 3D sonar caster. Pure numpy.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any, NamedTuple, TypeVar, overload

import numpy as np
import numpy.typing as npt

from bulletnav.core import fixed
from bulletnav.core.arrays import BoolArray, FloatArray, IntArray
from bulletnav.core.world.model import World

_FloatT = TypeVar("_FloatT", bound=np.floating[Any])


@overload
def wrap_angle(a: float) -> float: ...
@overload
def wrap_angle(a: npt.NDArray[_FloatT]) -> npt.NDArray[_FloatT]: ...
def wrap_angle(a: float | npt.NDArray[np.floating[Any]]) -> float | npt.NDArray[np.floating[Any]]:
    """Angle(s) into [-pi, pi). Works on floats and arrays."""
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi if isinstance(a, np.ndarray) \
        else (a + math.pi) % (2 * math.pi) - math.pi


class Pose2(NamedTuple):
    x: float  # [m]
    y: float  # [m]
    theta: float  # [rad] heading, counter-clockwise from world x


@dataclass(frozen=True)
class Shapes2D:
    """Footprints as arrays. Boxes: centre, half extents, yaw; cylinders: centre, radius."""
    box_center: FloatArray  # (B, 2) [m]
    box_half: FloatArray  # (B, 2) [m]
    box_yaw: FloatArray  # (B,) [rad]
    box_height: FloatArray  # (B,) [m]
    box_smooth: BoolArray  # (B,) bool: acoustic finish is smooth
    cyl_center: FloatArray  # (C, 2) [m]
    cyl_radius: FloatArray  # (C,) [m]
    cyl_height: FloatArray  # (C,) [m]
    cyl_smooth: BoolArray  # (C,) bool
    # mesh obstacles, P of them: outline edges grouped by polygon, and triangles
    poly_a: FloatArray = field(default_factory=lambda: np.zeros((0, 2)))  # (E, 2) [m] edge starts
    poly_b: FloatArray = field(default_factory=lambda: np.zeros((0, 2)))  # (E, 2) [m] edge ends
    poly_of: IntArray = field(default_factory=lambda: np.zeros(0, np.intp))  # (E,) its polygon, non-decreasing
    poly_height: FloatArray = field(default_factory=lambda: np.zeros(0))  # (P,) [m] top of the mesh
    poly_smooth: BoolArray = field(default_factory=lambda: np.zeros(0, bool))  # (P,) bool
    tri: FloatArray = field(default_factory=lambda: np.zeros((0, 3, 3)))  # (T, 3, 3) [m] corners
    tri_of: IntArray = field(default_factory=lambda: np.zeros(0, np.intp))  # (T,) its polygon (mesh)

    @staticmethod
    def from_world(world: World, walls: bool = True) -> Shapes2D:
        boxes = world.all_boxes() if walls else world.boxes
        cyls = world.cylinders
        return Shapes2D(
            box_center=np.array([b.center for b in boxes], float).reshape(-1, 2),
            box_half=np.array([b.size[:2] for b in boxes], float).reshape(-1, 2) / 2,
            box_yaw=np.array([b.yaw for b in boxes], float),
            box_height=np.array([b.size[2] for b in boxes], float),
            box_smooth=np.array([b.surface == "smooth" for b in boxes], bool),
            cyl_center=np.array([c.center for c in cyls], float).reshape(-1, 2),
            cyl_radius=np.array([c.radius for c in cyls], float),
            cyl_height=np.array([c.height for c in cyls], float),
            cyl_smooth=np.array([c.surface == "smooth" for c in cyls], bool),
            **_mesh_arrays(world),
        )

    @property
    def n_boxes(self) -> int:
        return len(self.box_yaw)

    @property
    def n_cylinders(self) -> int:
        return len(self.cyl_radius)

    @property
    def n_polygons(self) -> int:
        return len(self.poly_height)

    @property
    def poly_starts(self) -> IntArray:
        """(P,) index of each polygon's first edge (every polygon has edges)."""
        starts: IntArray = np.searchsorted(self.poly_of, np.arange(self.n_polygons))
        return starts


def _mesh_arrays(world: World) -> dict[str, Any]:
    """The poly_* and tri* fields of Shapes2D for the world's meshes."""
    loops = [(i, loop) for i, m in enumerate(world.meshes) for loop in m.outline]
    a = [loop for _, loop in loops]
    tris = [m.vertices[m.faces] for m in world.meshes]
    return {
        "poly_a": np.concatenate(a).reshape(-1, 2) if a else np.zeros((0, 2)),
        "poly_b": np.concatenate([np.roll(loop, -1, axis=0) for loop in a]).reshape(-1, 2) if a else np.zeros((0, 2)),
        "poly_of": np.concatenate([np.full(len(loop), i, np.intp) for i, loop in loops]) if a
        else np.zeros(0, np.intp),
        "poly_height": np.array([m.height for m in world.meshes], float),
        "poly_smooth": np.array([m.surface == "smooth" for m in world.meshes], bool),
        "tri": np.concatenate(tris).reshape(-1, 3, 3) if tris else np.zeros((0, 3, 3)),
        "tri_of": np.concatenate([np.full(len(m.faces), i, np.intp) for i, m in enumerate(world.meshes)])
        if tris else np.zeros(0, np.intp),
    }


def _to_box_frames(shapes: Shapes2D, points: FloatArray) -> FloatArray:
    """Points (N, 2) in every box's own frame: (N, B, 2)."""
    d = points[:, None, :] - shapes.box_center[None, :, :]
    c, s = np.cos(shapes.box_yaw), np.sin(shapes.box_yaw)
    return np.stack([c * d[..., 0] + s * d[..., 1], -s * d[..., 0] + c * d[..., 1]], axis=-1)


def distance_to_boxes(shapes: Shapes2D, points: npt.ArrayLike) -> FloatArray:
    """Distance (N, B) from each point to each box footprint (0 inside) [m]."""
    local = _to_box_frames(shapes, np.asarray(points, float).reshape(-1, 2))
    outside = np.maximum(np.abs(local) - shapes.box_half[None], 0.0)
    return np.hypot(outside[..., 0], outside[..., 1])


def distance_to_cylinders(shapes: Shapes2D, points: npt.ArrayLike) -> FloatArray:
    """Distance (N, C) from each point to each cylinder footprint (0 inside) [m]."""
    p = np.asarray(points, float).reshape(-1, 2)
    d: FloatArray = np.linalg.norm(p[:, None, :] - shapes.cyl_center[None], axis=-1)
    return np.maximum(d - shapes.cyl_radius[None], 0.0)


def point_segment_distances(points: FloatArray, a: FloatArray, b: FloatArray) -> FloatArray:
    """Distance (N, E) from each point (N, 2) to each segment a (E, 2) - b (E, 2) [m]."""
    ab = b - a
    rel = points[:, None, :] - a[None]
    den = np.maximum(np.einsum("ek,ek->e", ab, ab), 1e-300)
    t = np.clip(np.einsum("nek,ek->ne", rel, ab) / den, 0.0, 1.0)
    d: FloatArray = np.linalg.norm(rel - t[..., None] * ab[None], axis=-1)
    return d


def inside_polygons(shapes: Shapes2D, points: npt.ArrayLike) -> BoolArray:
    """(N, P): is each point inside each polygon (even-odd rule over all its loops)?"""
    p = np.asarray(points, float).reshape(-1, 2)
    if not shapes.n_polygons:
        return np.zeros((len(p), 0), bool)
    a, b = shapes.poly_a[None], shapes.poly_b[None]
    px, py = p[:, None, 0], p[:, None, 1]
    straddle = (a[..., 1] > py) != (b[..., 1] > py)
    with np.errstate(divide="ignore", invalid="ignore"):
        x_cross = a[..., 0] + (py - a[..., 1]) * (b[..., 0] - a[..., 0]) / (b[..., 1] - a[..., 1])
    crossings = (straddle & (px < x_cross)).astype(np.intp)
    inside: BoolArray = np.add.reduceat(crossings, shapes.poly_starts, axis=1) % 2 == 1
    return inside


def distance_to_polygons(shapes: Shapes2D, points: npt.ArrayLike) -> FloatArray:
    """Distance (N, P) from each point to each mesh outline's area (0 inside) [m]."""
    p = np.asarray(points, float).reshape(-1, 2)
    if not shapes.n_polygons:
        return np.zeros((len(p), 0))
    d = point_segment_distances(p, shapes.poly_a, shapes.poly_b)
    nearest: FloatArray = np.minimum.reduceat(d, shapes.poly_starts, axis=1)
    return np.where(inside_polygons(shapes, p), 0.0, nearest)


def clearance(shapes: Shapes2D, points: npt.ArrayLike) -> FloatArray:
    """Distance (N,) from each point to the nearest object [m]; inf if none."""
    p = np.asarray(points, float).reshape(-1, 2)
    parts = [distance_to_boxes(shapes, p), distance_to_cylinders(shapes, p), distance_to_polygons(shapes, p)]
    alld = np.concatenate(parts, axis=1)
    nearest: FloatArray = alld.min(axis=1) if alld.shape[1] else np.full(len(p), np.inf)
    return nearest


def nearest_clearance(shapes: Shapes2D, points: npt.ArrayLike) -> float:
    """clearance(shapes, points).min() [m], meeting only the mesh outline edges near the points.
    Exact: with c the points' centre, R their reach from it and D the clearance at c, every
    point's clearance is at most D + R, and an edge farther than D + 2R from c is farther than
    that from every point; a point inside a mesh lies within R of c, so only meshes that near
    are tested for inside. Rig.clearance's footprint against 640,000 edges: 25 s -> ms."""
    p = np.asarray(points, float).reshape(-1, 2)
    if not shapes.n_polygons or len(p) < 2:
        return float(clearance(shapes, p).min(initial=np.inf))
    c = p.mean(axis=0)
    reach = float(np.linalg.norm(p - c, axis=1).max())
    from_c = point_segment_distances(c[None], shapes.poly_a, shapes.poly_b)  # (1, E) [m]
    area = np.where(inside_polygons(shapes, c[None]), 0.0, np.minimum.reduceat(from_c, shapes.poly_starts, axis=1))[0]
    solid = np.concatenate([distance_to_boxes(shapes, p), distance_to_cylinders(shapes, p)], axis=1)
    bound = min(float(area.min()), float(solid.min(initial=np.inf)) + reach) + 2 * reach  # >= D + 2R
    near = from_c[0] <= bound
    edges = point_segment_distances(p, shapes.poly_a[near], shapes.poly_b[near]).min(axis=1, initial=np.inf)
    close = np.nonzero(area <= reach)[0]
    if len(close):
        keep = np.isin(shapes.poly_of, close)
        sub = replace(shapes, poly_a=shapes.poly_a[keep], poly_b=shapes.poly_b[keep],
                      poly_of=np.searchsorted(close, shapes.poly_of[keep]), poly_height=shapes.poly_height[close],
                      poly_smooth=shapes.poly_smooth[close])
        edges = np.where(inside_polygons(sub, p).any(axis=1), 0.0, edges)
    return float(min(edges.min(), solid.min(initial=np.inf)))


def nearest_shape(shapes: Shapes2D, points: npt.ArrayLike) -> tuple[str, int] | None:
    """The shape nearest to any of the points, as ("box" | "cylinder" | "mesh", its index in
    shapes); None when there is none. Ties go to the first (boxes, then cylinders, meshes)."""
    p = np.asarray(points, float).reshape(-1, 2)
    best: tuple[float, str, int] | None = None
    for kind, d in (("box", distance_to_boxes(shapes, p)), ("cylinder", distance_to_cylinders(shapes, p)),
                    ("mesh", distance_to_polygons(shapes, p))):
        if d.size:
            per_shape = d.min(axis=0)
            j = int(per_shape.argmin())
            if best is None or per_shape[j] < best[0]:
                best = (float(per_shape[j]), kind, j)
    return None if best is None else (best[1], best[2])


def rect_corners(pose: Pose2, length: float, width: float, forward_offset: float = 0.0) -> FloatArray:
    """Corners (4, 2) of a rectangle length x width [m] whose centre sits
    forward_offset [m] ahead of the pose along its heading."""
    c, s = math.cos(pose.theta), math.sin(pose.theta)
    cx, cy = pose.x + c * forward_offset, pose.y + s * forward_offset
    hl, hw = length / 2, width / 2
    local = np.array([(hl, hw), (-hl, hw), (-hl, -hw), (hl, -hw)])
    return np.column_stack([cx + c * local[:, 0] - s * local[:, 1],
                            cy + s * local[:, 0] + c * local[:, 1]])


def _sat_overlap(a: FloatArray, b: FloatArray) -> bool:
    """Separating-axis test for two convex quadrilaterals (4, 2) each."""
    for poly in (a, b):
        edges = np.roll(poly, -1, axis=0) - poly
        for ex, ey in edges:
            axis = np.array([-ey, ex])
            pa, pb = a[:, 0] * axis[0] + a[:, 1] * axis[1], b[:, 0] * axis[0] + b[:, 1] * axis[1]
            if pa.max() < pb.min() or pb.max() < pa.min():
                return False
    return True


def _box_corners(shapes: Shapes2D, i: int) -> FloatArray:
    c, s = math.cos(shapes.box_yaw[i]), math.sin(shapes.box_yaw[i])
    hx, hy = shapes.box_half[i]
    local = np.array([(hx, hy), (-hx, hy), (-hx, -hy), (hx, -hy)])
    corners: FloatArray = shapes.box_center[i] + fixed.rotate(local, c, s)
    return corners


def rect_collides(shapes: Shapes2D, corners: FloatArray) -> bool:
    """Does the rectangle with corners (4, 2) overlap any object footprint?"""
    centre = corners.mean(axis=0)
    reach = np.linalg.norm(corners - centre, axis=1).max()
    for i in range(shapes.n_boxes):
        if np.linalg.norm(shapes.box_center[i] - centre) > reach + np.linalg.norm(shapes.box_half[i]):
            continue  # too far apart to touch
        if _sat_overlap(corners, _box_corners(shapes, i)):
            return True
    if shapes.n_cylinders:
        # circle vs rectangle: distance from the centre to the rectangle <= r
        edge = corners[1] - corners[0]
        yaw = math.atan2(edge[1], edge[0]) + math.pi
        rect = Shapes2D(centre[None], np.array([[np.linalg.norm(corners[0] - corners[1]) / 2,
                                                  np.linalg.norm(corners[1] - corners[2]) / 2]]),
                        np.array([yaw]), np.zeros(1), np.zeros(1, bool),
                        np.zeros((0, 2)), np.zeros(0), np.zeros(0), np.zeros(0, bool))
        d = distance_to_boxes(rect, shapes.cyl_center)[:, 0]
        if np.any(d <= shapes.cyl_radius):
            return True
    return bool(shapes.n_polygons) and _rect_meets_polygons(shapes, corners, centre, reach)


def _rect_meets_polygons(shapes: Shapes2D, corners: FloatArray, centre: FloatArray, reach: float) -> bool:
    """A convex quadrilateral (4, 2) against the outlines: an edge end inside it, an edge
    crossing one of its sides, or the whole of it inside a polygon."""
    near = point_segment_distances(centre[None], shapes.poly_a, shapes.poly_b)[0] <= reach
    if near.any():
        a, b = shapes.poly_a[near], shapes.poly_b[near]
        sides = np.roll(corners, -1, axis=0) - corners  # counter-clockwise or clockwise, consistently
        cross = sides[None, :, 0] * (a[:, None, 1] - corners[None, :, 1]) \
            - sides[None, :, 1] * (a[:, None, 0] - corners[None, :, 0])
        if np.any(np.all(cross >= 0, axis=1) | np.all(cross <= 0, axis=1)):
            return True  # an edge's start lies in the rectangle
        if _segments_cross(a, b, corners, np.roll(corners, -1, axis=0)):
            return True
    return bool(inside_polygons(shapes, centre[None]).any())


def _segments_cross(a: FloatArray, b: FloatArray, c: FloatArray, d: FloatArray) -> bool:
    """Does any segment a-b (E, 2) meet any segment c-d (S, 2) (touching counts)?"""
    def orient(p: FloatArray, q: FloatArray, r: FloatArray) -> FloatArray:
        o: FloatArray = (q[..., 0] - p[..., 0]) * (r[..., 1] - p[..., 1]) \
            - (q[..., 1] - p[..., 1]) * (r[..., 0] - p[..., 0])
        return o
    A, B, C, D = a[:, None], b[:, None], c[None], d[None]
    return bool(np.any((orient(A, B, C) * orient(A, B, D) <= 0) & (orient(C, D, A) * orient(C, D, B) <= 0)))


def disc_collides(shapes: Shapes2D, xy: npt.ArrayLike, radius: float) -> bool:
    """Does a disc of radius [m] at xy touch any object footprint?"""
    return bool(clearance(shapes, np.asarray(xy, float)[None])[0] <= radius)
