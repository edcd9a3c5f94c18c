"""The mesh files a URDF names, read with trimesh before PyBullet sees them.

PyBullet trusts a robot file's meshes: a binary STL whose header count wraps
its 32-bit size check (85,899,346 triangles in an 88-byte file) crashes the
process, and a mesh it cannot read is dropped with only a b3Warning, so the
robot loads without that shape. mesh_problem(path, name) says why one
<mesh filename> is unusable, as the world's meshes are checked
(core/mesh_files.py): a format PyBullet loads (URDF_FORMATS, by extension:
PLY and OFF it does not read), a binary STL (PyBullet reads no ASCII STL)
whose size is exactly 84 + 50 n bytes, at most MAX_URDF_FACES triangles,
finite vertices, and not degenerate (some triangle has an area, the mesh
spans two axes; watertight is not required: a visual may be a shell).
"""
from __future__ import annotations

import functools
import os
from pathlib import Path

import numpy as np

from bulletnav.core.mesh_files import MeshFileError, parse_mesh, quiet
from bulletnav.fileio import read_input_bytes

URDF_FORMATS = ("stl", "obj", "dae")  # what PyBullet's URDF importer loads
MAX_URDF_FACES = 50_000  # triangles per robot mesh (PyBullet hulls each collision mesh)
MIN_SPAN = 1e-6  # [m] a mesh spanning less than this in two axes is a line or a point


def mesh_problem(path: Path, name: str) -> str | None:
    """Why the mesh file `path` (written `name` in the URDF) is unusable; None if sound."""
    where = f"<mesh filename={name!r}>"
    suffix = path.suffix.lower().lstrip(".")
    if suffix not in URDF_FORMATS:
        return (f"{where}: unknown mesh format {path.suffix!r} (PyBullet loads "
                f"{', '.join('.' + f for f in URDF_FORMATS)})")
    st = os.stat(path)
    return _problem(str(path), where, suffix, st.st_mtime_ns, st.st_size)


@functools.lru_cache(maxsize=32)
def _problem(path: str, where: str, suffix: str, mtime_ns: int, size: int) -> str | None:
    try:
        mesh, vertices, faces = parse_mesh(read_input_bytes(path), suffix, where, MAX_URDF_FACES,
                                           "a URDF mesh", raw=True)
    except (OSError, ValueError) as err:  # MeshFileError is a ValueError
        return str(err) if isinstance(err, MeshFileError) else f"{where}: cannot read ({err})"
    with quiet():
        area = float(mesh.area)
    spans = np.ptp(vertices, axis=0)
    if not area > 0 or int((spans >= MIN_SPAN).sum()) < 2:
        return f"{where}: degenerate mesh ({len(faces):,} triangles of total area {area:g} m^2)"
    return None
