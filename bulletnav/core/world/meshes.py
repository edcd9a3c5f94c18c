"""Mesh obstacles ([[mesh]] in a world file): read with trimesh, checked, placed, cut.

read_mesh_entry(rep, where, table, folder) reads one [[mesh]] table for the
loader; place_mesh(path, file, center, scale, yaw, surface) -> Mesh, or
MeshError whose message is one line. The file (OBJ, STL, PLY or OFF, at most 10 MB, read through
fileio.read_input_bytes) must hold one closed solid (watertight, consistently
wound, with a volume) of at most MAX_FACES triangles (core/mesh_files.py reads
it: a binary STL's header count matches its size, no warnings reach stderr).
Placed, each side measures at least mesh_files.MIN_EXTENT (5 mm). It is scaled, turned by
yaw about z and moved so that its own origin lands at (center, 0), then cut
with trimesh.section at the sonar plane: the closed loops of that cut are the
outline that collisions, clearance and the level sonar use (core/geometry.py
Shapes2D), while the triangles themselves go to PyBullet and to the 3D
analytic caster. The sonar plane is the shipped tricycle's sonar height, read
from its URDF (0.40 m, the point robot's too). A mesh that does not reach the
plane has no outline and is refused, as the 2D layers could not see it.
trimesh (about a second to import) is imported only when a mesh is read.
"""
from __future__ import annotations

import functools
import hashlib
import math
import os
import stat
from pathlib import Path
from typing import Any

import numpy as np

from bulletnav.core import fixed
from bulletnav.core.arrays import FloatArray, IntArray
from bulletnav.core.budgets import BUDGETS
from bulletnav.core.mesh_files import MeshFileError, parse_mesh, quiet, thin_problem
from bulletnav.core.robot.kinematics import TricycleParams
from bulletnav.core.world import fields as rules
from bulletnav.core.world.model import Mesh
from bulletnav.fileio import read_input_bytes

FORMATS = ("obj", "stl", "ply", "off")  # file name endings trimesh reads here
MAX_FACES = 20_000  # triangles per mesh: bounds the analytic caster's work (rays x triangles)
MIN_LOOP_POINTS = 3  # a loop of the cut with fewer points is noise


MeshError = MeshFileError  # a mesh file that cannot be an obstacle; str() is one line (without the key)


def sonar_plane() -> float:
    """[m] the height the outlines are cut at: the shipped tricycle's sonar (its URDF)."""
    return TricycleParams().sonar_height


def place_mesh(path: Path, file: str, center: tuple[float, float], scale: float = 1.0,
               yaw: float = 0.0, surface: str = "corrugated") -> Mesh:
    """The Mesh of one [[mesh]] entry; `path` is the file, `file` its name in the world file."""
    digest, local, faces = _read(path)
    c, s = math.cos(yaw), math.sin(yaw)
    scaled = scale * local  # turned by yaw about z, without a BLAS product (core/fixed.py)
    vertices = np.column_stack([fixed.rotate(scaled[:, :2], c, s) + center, scaled[:, 2]])
    vertices.flags.writeable = False
    if why := thin_problem(vertices):
        raise MeshError(f"{path}: {why}")
    outline = _cut(vertices, faces, sonar_plane())
    low, high = vertices[:, 2].min(), vertices[:, 2].max()
    if not outline and low <= sonar_plane() <= high:
        raise MeshError(f"{path}: its cut at the sonar plane ({sonar_plane():g} m) has no closed outline "
                        "of 3 or more distinct points, so collisions and the 2D sonar could not see it")
    if not outline:
        raise MeshError(f"{path}: spans z = {low:g} .. {high:g} m and so does not reach the sonar plane "
                        f"({sonar_plane():g} m), where collisions and the 2D sonar see obstacles")
    return Mesh(file, center, scale, yaw, surface, digest, vertices, faces, outline)


def read_mesh_entry(rep: rules.Report, where: str, t: dict[str, Any], folder: Path) -> Mesh | None:
    """A [[mesh]] entry of a world file (its keys checked by the loader), the file read and
    placed; None after adding its problems to rep."""
    file = rules.field(rep, where, t, "file", rules.read_string)
    center = rules.field(rep, where, t, "center", rules.vector_reader(2))
    scale = rules.field(rep, where, t, "scale", rules.read_scale, 1.0)
    yaw = rules.field(rep, where, t, "yaw", rules.read_number, 0.0)
    surface = rules.field(rep, where, t, "surface", rules.read_surface, "corrugated")
    if file is None or center is None or scale is None or yaw is None or surface is None:
        return None
    if not file.strip():
        rep.add(f"{where}.file", "expected a mesh file name, got an empty string")
        return None
    try:
        return place_mesh(folder / file, file, center, scale, math.radians(yaw), surface)
    except MeshError as err:
        rep.add(f"{where}.file", str(err))
        return None


def _read(path: Path) -> tuple[str, FloatArray, IntArray]:
    """(digest, vertices (V, 3), faces (F, 3)) of a mesh file, cached per file version."""
    suffix = path.suffix.lower().lstrip(".")
    if suffix not in FORMATS:
        raise MeshError(f"{path}: unknown mesh format {path.suffix!r} (one of "
                        f"{', '.join('.' + f for f in FORMATS)})")
    try:
        st = os.stat(path)
    except FileNotFoundError:
        raise MeshError(f"{path}: mesh file not found") from None
    except (OSError, ValueError) as err:  # ValueError: a NUL byte in the name
        raise MeshError(f"{path}: cannot read the mesh ({getattr(err, 'strerror', None) or err})") from None
    return _read_version(str(path), suffix, st.st_mtime_ns, st.st_size)


@functools.lru_cache(maxsize=32)
def _read_version(path: str, suffix: str, mtime_ns: int, size: int) -> tuple[str, FloatArray, IntArray]:
    try:
        data = read_input_bytes(path)
    except (OSError, ValueError) as err:
        raise MeshError(f"{path}: cannot read the mesh ({getattr(err, 'strerror', None) or err})") from None
    mesh, vertices, faces = parse_mesh(data, suffix, path, MAX_FACES, "a mesh obstacle")
    _check_solid(path, mesh)
    vertices.flags.writeable = faces.flags.writeable = False
    return hashlib.sha256(data).hexdigest()[:16], vertices, faces


def _check_solid(path: str, mesh: Any) -> None:
    with quiet():  # trimesh's volume of a flat mesh divides by zero
        if not mesh.is_watertight:
            raise MeshError(f"{path}: not watertight (some edges do not join exactly two triangles)")
        if not mesh.is_volume:
            raise MeshError(f"{path}: not a closed solid (inconsistent winding or no volume)")


def _cut(vertices: FloatArray, faces: IntArray, z: float) -> tuple[FloatArray, ...]:
    """Closed loops (K, 2) of the cut at height z, without repeated points (no edge of length 0)."""
    import trimesh

    with quiet():
        solid = trimesh.Trimesh(vertices=vertices, faces=faces, process=False)
        section = solid.section(plane_origin=[0.0, 0.0, z], plane_normal=[0.0, 0.0, 1.0])
    if section is None:
        return ()
    loops = []
    for line in section.discrete:
        xy = np.array(line[:, :2], float)
        xy = xy[np.any(xy != np.roll(xy, -1, axis=0), axis=1)]  # each point unlike the next (cyclic)
        if len(xy) >= MIN_LOOP_POINTS:
            xy.flags.writeable = False
            loops.append(xy)
    return tuple(loops)


def triangles_problem(meshes: list[tuple[int, Mesh]]) -> str | None:
    """What is wrong with the triangles of a world's meshes taken together (BUDGETS.world_triangles:
    each step's clearance and sonar work grows with them), or None."""
    total = sum(len(m.faces) for _, m in meshes)
    return BUDGETS.world_triangles.problem(f"its {len(meshes)} meshes hold", total,
                                           "use fewer or coarser meshes")


def mesh_bytes_problem(entries: object, folder: Path) -> str | None:
    """What is wrong with the bytes of a world's distinct mesh files taken together
    (BUDGETS.world_mesh_bytes), from their sizes before any is read; or None. Files that
    cannot be stat()ed count 0 here: their own entry says what is wrong with them."""
    files = {t["file"] for t in entries if isinstance(t, dict) and isinstance(t.get("file"), str)} \
        if isinstance(entries, list) else set()
    total = 0
    for file in files:
        try:
            st = os.stat(folder / file)
        except (OSError, ValueError):
            continue
        total += st.st_size if stat.S_ISREG(st.st_mode) else 0
    return BUDGETS.world_mesh_bytes.problem(f"its {len(files)} mesh files hold", total,
                                            "use fewer or smaller mesh files")
