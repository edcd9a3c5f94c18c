"""Make the shipped mesh obstacles, worlds/meshes/{chair,table}.obj, from trimesh primitives.

    .venv/bin/python tools/make_meshes.py           # write worlds/meshes/*.obj
    .venv/bin/python tools/make_meshes.py --check   # exit 1 if a file differs from what this makes

The "chairs and tables in an office" of the paper's section 6, as the sonar
at 0.40 m meets them: legs below a seat or a top.
  chair  seat 0.44 x 0.44 m, 0.03 m thick, top at 0.46 m; four round steel legs
         (0.015 m radius, 16 sides) at +-0.19 m; the rear legs go on up as
         the backrest's posts to 0.86 m, with a 0.20 m high back panel between.
  table  top 1.20 x 0.70 m, 0.03 m thick, at 0.72-0.75 m; four square legs
         0.05 m on a side, their centres 0.55 m and 0.30 m from the middle.
Each is the union of its parts (trimesh.boolean.union, manifold engine): one
closed solid. Origin: the middle of the footprint on the floor; x forward
(the chair faces +x, its back at -x), z up; metres. The OBJ is written here,
not by trimesh's exporter, from the surface alone, so that no engine version,
float noise or CPU changes a byte (issue 24): vertices on a 1 um integer grid;
each planar patch (faces within 2 um of one plane) reduced to its outline,
without the points where every outline through them goes straight on (a cap's
centre, an edge split by the engine); each outline cut into triangles by
GEOS's constrained Delaunay triangulation on those integers; vertices sorted
by x, y, z, faces renumbered, each started at its smallest index (winding
kept) and sorted; coordinates printed from the integers.
"""
from __future__ import annotations

import argparse
import io
import sys
from pathlib import Path

import numpy as np
import shapely
import trimesh

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "worlds" / "meshes"
DECIMALS = 6  # [m] 1 um


def _box(size: tuple[float, float, float], centre: tuple[float, float, float]) -> trimesh.Trimesh:
    return trimesh.creation.box(extents=size, transform=trimesh.transformations.translation_matrix(centre))


def _post(radius: float, x: float, y: float, z0: float, z1: float) -> trimesh.Trimesh:
    """A round leg (16 sides) from z0 to z1 [m] at (x, y)."""
    leg = trimesh.creation.cylinder(radius=radius, height=z1 - z0, sections=16)
    leg.apply_translation((x, y, (z0 + z1) / 2))
    return leg


def chair() -> trimesh.Trimesh:
    r, at, seat_top = 0.015, 0.19, 0.46
    parts = [_box((0.44, 0.44, 0.03), (0.0, 0.0, seat_top - 0.015))]
    parts += [_post(r, x, y, 0.0, seat_top - 0.01) for x in (at, -at) for y in (at, -at) if x > 0]
    parts += [_post(r, -at, y, 0.0, 0.86) for y in (at, -at)]  # rear legs: the back's posts
    parts.append(_box((0.02, 0.40, 0.20), (-at, 0.0, 0.74)))  # back panel between the posts
    return trimesh.boolean.union(parts, engine="manifold")


def table() -> trimesh.Trimesh:
    parts = [_box((1.20, 0.70, 0.03), (0.0, 0.0, 0.735))]
    parts += [_box((0.05, 0.05, 0.725), (x, y, 0.3625)) for x in (0.55, -0.55) for y in (0.30, -0.30)]
    return trimesh.boolean.union(parts, engine="manifold")


UM = 10 ** DECIMALS  # grid points per metre
TOL = 2  # [um] off a plane or a line by at most this: on it (the engine's float noise is < 0.1 um)


def _groups(v: np.ndarray, faces: np.ndarray) -> list[list[int]]:
    """The faces in planar patches: neighbours across an edge join when the far vertex of
    each lies within TOL of the other's plane and their normals agree."""
    normals = np.cross(v[faces[:, 1]] - v[faces[:, 0]], v[faces[:, 2]] - v[faces[:, 0]]).astype(float)
    normals /= np.linalg.norm(normals, axis=1)[:, None]
    parent = list(range(len(faces)))

    def root(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    by_edge: dict[tuple[int, int], list[int]] = {}
    for f, tri in enumerate(faces.tolist()):
        for a, b in zip(tri, tri[1:] + tri[:1], strict=True):
            by_edge.setdefault((min(a, b), max(a, b)), []).append(f)
    for f, g in (pair for pair in by_edge.values() if len(pair) == 2):
        far = [int(np.abs((v[faces[h]] - v[faces[k][0]]) @ normals[k]).max()) for h, k in ((f, g), (g, f))]
        if max(far) <= TOL and normals[f] @ normals[g] > 0:
            parent[root(f)] = root(g)
    patches: dict[int, list[int]] = {}
    for f in range(len(faces)):
        patches.setdefault(root(f), []).append(f)
    return sorted(patches.values())


def _loops(faces: np.ndarray, patch: list[int]) -> list[list[int]]:
    """The boundary of a patch as closed loops, each along the faces' winding."""
    half = {(a, b) for tri in faces[patch].tolist() for a, b in zip(tri, tri[1:] + tri[:1], strict=True)}
    succ = {a: b for a, b in half if (b, a) not in half}
    assert len(succ) == sum(1 for a, b in half if (b, a) not in half), "a patch's loops touch"
    loops = []
    while succ:
        loop = [min(succ)]
        while succ[loop[-1]] != loop[0]:
            loop.append(succ.pop(loop[-1]))
        succ.pop(loop[-1])
        loops.append(loop)
    return loops


def _straight(v: np.ndarray, u: int, c: int, w: int) -> bool:
    """c lies on the segment u-w (within TOL)."""
    a, b = v[c] - v[u], v[w] - v[c]
    return float(np.linalg.norm(np.cross(a, b))) <= TOL * float(np.linalg.norm(v[w] - v[u])) and a @ b > 0


def _triangulate(v: np.ndarray, rings: list[list[int]]) -> list[list[int]]:
    """A patch's polygon (first ring the outside, then the holes) in triangles: GEOS's
    constrained Delaunay triangulation of the exact integer coordinates (earcut loses
    triangles when holes line up, as the table's legs do), wound as the outside ring."""
    newell = sum(np.cross(v[a], v[b]) for a, b in zip(rings[0], rings[0][1:] + rings[0][:1], strict=True))
    axis = int(np.argmax(np.abs(newell)))
    cols = [(axis + 1) % 3, (axis + 2) % 3]
    at = {tuple(v[i, cols].tolist()): i for ring in rings for i in ring}
    polygon = shapely.Polygon(v[rings[0]][:, cols].tolist(), [v[r][:, cols].tolist() for r in rings[1:]])
    tris = [[at[tuple(int(c) for c in xy)] for xy in t.exterior.coords[:3]]
            for t in shapely.constrained_delaunay_triangles(polygon).geoms]
    assert {i for t in tris for i in t} == set(at.values()), "the triangulation dropped a vertex"
    want = np.sign(newell[axis])
    return [t if _turn(v[t][:, cols]) == want else [t[0], t[2], t[1]] for t in tris]


def _turn(p: np.ndarray) -> int:
    """+1 if the 2-D points p[0], p[1], p[2] go counter-clockwise, -1 if clockwise."""
    (ax, ay), (bx, by) = p[1] - p[0], p[2] - p[0]
    return int(np.sign(ax * by - ay * bx))


def canonical(mesh: trimesh.Trimesh) -> tuple[np.ndarray, np.ndarray]:
    """(vertices [um] as integers, sorted; triangles): the same for any triangulation of
    the same surface (to TOL), so for any boolean engine's version and float noise. Each
    planar patch becomes its outline (points where the outline goes straight on, in every
    patch that has them, left out), cut into triangles by GEOS."""
    v, inverse = np.unique(np.rint(np.asarray(mesh.vertices, float) * UM).astype(np.int64), axis=0,
                           return_inverse=True)
    faces = inverse.reshape(-1)[np.asarray(mesh.faces)]
    faces = faces[(faces[:, 0] != faces[:, 1]) & (faces[:, 1] != faces[:, 2]) & (faces[:, 0] != faces[:, 2])]
    patches = [_loops(faces, patch) for patch in _groups(v, faces)]
    corners = {c for loops in patches for loop in loops for u, c, w in zip(loop[-1:] + loop[:-1], loop,
                                                                            loop[1:] + loop[:1], strict=True)
               if not _straight(v, u, c, w)}
    tris = []
    for loops in patches:
        rings = [[i for i in loop if i in corners] for loop in loops]
        rings = [ring[ring.index(min(ring)):] + ring[:ring.index(min(ring))] for ring in rings]
        area = [abs(_area(v, ring)) for ring in rings]
        outside = int(np.argmax(area))
        tris += _triangulate(v, [rings[outside]] + sorted(r for k, r in enumerate(rings) if k != outside))
    used = np.unique(np.array(tris))
    rank = np.full(len(v), -1)
    rank[used] = np.arange(len(used))
    out = rank[np.array(tris)]
    out = np.stack([np.roll(f, -int(np.argmin(f))) for f in out])
    return v[used], out[np.lexsort(out.T[::-1])]


def _area(v: np.ndarray, ring: list[int]) -> float:
    p = v[ring].astype(float)
    return float(np.linalg.norm(sum(np.cross(p[i], p[(i + 1) % len(p)]) for i in range(len(p))))) / 2


def _metres(um: int) -> str:
    """An integer number of micrometres as metres with 6 decimals, exactly (no float printing)."""
    whole, frac = divmod(abs(int(um)), UM)
    return f"{'-' if um < 0 else ''}{whole}.{frac:06d}"


def obj_text(mesh: trimesh.Trimesh, title: str) -> str:
    """The canonical OBJ of a mesh (module docstring)."""
    vertices, faces = canonical(mesh)
    lines = [f"# {title}: made by tools/make_meshes.py from trimesh primitives; metres, z up",
             f"# {len(vertices)} vertices, {len(faces)} triangles"]
    lines += ["v " + " ".join(_metres(c) for c in p) for p in vertices.tolist()]
    lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in faces.tolist()]
    return "\n".join(lines) + "\n"


MESHES = {"chair.obj": (chair, "an office chair"), "table.obj": (table, "an office table")}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="compare with worlds/meshes/ instead of writing")
    args = ap.parse_args(argv)
    OUT.mkdir(parents=True, exist_ok=True)
    stale = []
    for name, (make, title) in MESHES.items():
        mesh = make()
        text = obj_text(mesh, title)
        assert trimesh.load(io.StringIO(text), file_type="obj").is_volume, f"{name}: no closed solid"
        if args.check:
            if not (OUT / name).is_file() or (OUT / name).read_text() != text:
                stale.append(name)
            continue
        (OUT / name).write_text(text)
        print(f"{name}: {text.splitlines()[1][2:]}, "
              f"bounds {np.round(mesh.bounds, 3).tolist()} m")
    if stale:
        print(f"differ from what tools/make_meshes.py makes: {', '.join(stale)}", file=sys.stderr)
    return 1 if stale else 0


if __name__ == "__main__":
    raise SystemExit(main())
