"""Reading a mesh file with trimesh, quietly and with bounds (world and URDF meshes).

parse_mesh(data, suffix, where, max_faces) -> (trimesh.Trimesh, vertices, faces)
or MeshFileError whose message is one line. Before trimesh parses anything, a
binary STL's header count must match the file size exactly (84 + 50 n bytes):
PyBullet checks that sum in 32 bits, so a count of 85,899,346 triangles wraps
to an 88-byte file and crashes it (issue 25). trimesh's numpy warnings (a
zero volume divides by zero) and its log lines are silenced inside quiet(), so
a bad mesh is one line, never a RuntimeWarning on stderr. Used by
core/world/meshes.py (obstacles) and core/robot/urdf_check.py (robot files).
trimesh (about a second to import) is imported only when a mesh is read.
"""
from __future__ import annotations

import contextlib
import io
import logging
import struct
import warnings
from collections.abc import Iterator
from typing import Any

import numpy as np

from bulletnav.core.arrays import FloatArray, IntArray

STL_HEADER = 84  # [bytes] 80 of text and the uint32 triangle count
STL_TRIANGLE = 50  # [bytes] normal, three corners (12 float32) and a uint16
MIN_EXTENT = 0.005  # [m] a mesh obstacle's least side: thinner would slip between sonar rays


class MeshFileError(ValueError):
    """A mesh file that cannot be used; str() is one line."""


@contextlib.contextmanager
def quiet() -> Iterator[None]:
    """No Python warnings, numpy floating-point warnings or trimesh log lines inside."""
    log = logging.getLogger("trimesh")
    disabled, log.disabled = log.disabled, True
    try:
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore")
            yield
    finally:
        log.disabled = disabled


def stl_problem(data: bytes, ascii_ok: bool = True) -> str | None:
    """Why STL bytes are no sound STL (None: sound as far as the header goes)."""
    if ascii_ok and data[:5].lower() == b"solid" and b"facet" in data[:4096]:
        return None  # ASCII STL: trimesh parses the text
    if len(data) < STL_HEADER:
        return f"a binary STL has an {STL_HEADER}-byte header, the file has {len(data)} bytes"
    (count,) = struct.unpack_from("<I", data, 80)
    expected = STL_HEADER + STL_TRIANGLE * count
    if expected != len(data):
        return (f"binary STL header claims {count:,} triangles ({expected:,} bytes) but the file has "
                f"{len(data):,} bytes")
    return None


def parse_mesh(data: bytes, suffix: str, where: str, max_faces: int, what: str = "a mesh",
               raw: bool = False) -> tuple[Any, FloatArray, IntArray]:
    """(trimesh.Trimesh, vertices (V, 3), faces (F, 3)) of mesh bytes, bounded and finite;
    `what` names the mesh in the triangle bound's message ("a mesh obstacle"). raw: the
    file as PyBullet would read it (binary STL only, trimesh's clean-up off, so a NaN
    vertex is seen rather than dropped)."""
    if suffix == "stl" and (why := stl_problem(data, ascii_ok=not raw)):
        raise MeshFileError(f"{where}: {why}")
    import trimesh  # heavy: only when a mesh is read

    with quiet():
        try:
            mesh = trimesh.load(io.BytesIO(data), file_type=suffix, force="mesh", process=not raw)
        except Exception as err:  # a third-party parser: any failure is a bad file
            raise MeshFileError(f"{where}: cannot read the mesh ({type(err).__name__}: {err})") from None
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise MeshFileError(f"{where}: no triangles in the mesh")
    if len(mesh.faces) > max_faces:
        raise MeshFileError(f"{where}: {len(mesh.faces):,} triangles, {what} has at most {max_faces:,}")
    vertices, faces = np.array(mesh.vertices, float), np.array(mesh.faces, np.intp)
    if not np.isfinite(vertices).all():
        raise MeshFileError(f"{where}: vertex coordinates must be finite")
    return mesh, vertices, faces


def thin_problem(vertices: FloatArray, least: float = MIN_EXTENT) -> str | None:
    """Why placed vertices make too thin a body (None: every side is at least `least` m)."""
    size = vertices.max(axis=0) - vertices.min(axis=0)
    if (size >= least).all():
        return None
    shown = " x ".join(f"{s:g}" for s in size)
    return f"too thin: it measures {shown} m (x, y, z), each side must be at least {least:g} m"
