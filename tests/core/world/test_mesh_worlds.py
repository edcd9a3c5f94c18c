"""[[mesh]] obstacles in world files: read with trimesh, checked, placed, cut at the sonar plane."""
import importlib.util
import math
import os

import numpy as np
import pytest
import trimesh
from shapely.geometry import Polygon

from bulletnav.core.geometry import Shapes2D, clearance
from bulletnav.core.world import meshes as mesh_module
from bulletnav.core.world.loader import dump_world, load_world, parse_world, world_problems
from bulletnav.core.world.meshes import sonar_plane
from bulletnav.errors import UserError
from bulletnav.resources import worlds_dir
from bulletnav.runner.jobs import Job
from bulletnav.runner.options import EpisodeOptions

OFFICE = worlds_dir() / "office-1-chairs-tables.toml"
HEAD = 'name = "m"\narena = [8.0, 6.0]\n[[task]]\nstart = [0.5, 0.5, 0.0]\ngoal = [7.5, 5.5]\n'


def write_prism(path, outline, height, holes=()):
    """An upright prism (OBJ) over a shapely outline, from z = 0 to height [m]."""
    solid = trimesh.creation.extrude_polygon(Polygon(outline, holes), height)
    path.write_text(trimesh.exchange.obj.export_obj(solid))
    return path


def mesh_world(tmp_path, entry: str, name="thing.obj"):
    """A world file in tmp_path with one [[mesh]] entry (its lines) for the file `name`."""
    path = tmp_path / "w.toml"
    path.write_text(HEAD + f'[[mesh]]\nfile = "{name}"\n' + entry)
    return path


def test_the_office_world_has_its_furniture_cut_at_the_legs():
    world = load_world(OFFICE)
    assert [m.file for m in world.meshes] == ["meshes/table.obj", "meshes/chair.obj", "meshes/chair.obj",
                                              "meshes/table.obj", "meshes/chair.obj", "meshes/chair.obj"]
    assert sonar_plane() == 0.4  # the shipped tricycle's sonar height, from its URDF
    table, chair = world.meshes[0], world.meshes[1]
    assert (table.height, chair.height) == pytest.approx((0.75, 0.86))
    assert len(table.outline) == len(chair.outline) == 4  # four legs each at 0.40 m
    legs = [Polygon(loop).area for loop in table.outline]
    assert legs == pytest.approx([0.05 * 0.05] * 4)  # square legs, 0.05 m a side
    assert all(Polygon(loop).area == pytest.approx(math.pi * 0.015 ** 2, rel=0.03) for loop in chair.outline)
    # the robot may stand under the table top (between its legs), not on a leg
    shapes = Shapes2D.from_world(world)
    assert clearance(shapes, np.array([[2.8, 4.2]]))[0] == pytest.approx(math.hypot(0.525, 0.275))
    assert clearance(shapes, np.array([[3.35, 4.5]]))[0] == 0.0


def test_a_mesh_is_placed_by_centre_scale_and_yaw(tmp_path):
    write_prism(tmp_path / "thing.obj", [(0, 0), (1, 0), (1, 0.2), (0, 0.2)], 1.0)
    world = load_world(mesh_world(tmp_path, 'center = [3.0, 2.0]\nscale = 0.5\nyaw = 90.0\n'))
    [m] = world.meshes
    lo, hi = m.vertices.min(axis=0), m.vertices.max(axis=0)
    assert lo == pytest.approx([2.9, 2.0, 0.0]) and hi == pytest.approx([3.0, 2.5, 0.5])
    assert Polygon(m.outline[0]).area == pytest.approx(0.5 * 0.1)


def test_dump_world_writes_meshes_back():
    world = load_world(OFFICE)
    again = parse_world(dump_world(world), str(OFFICE))
    assert again == world and [m.digest for m in again.meshes] == [m.digest for m in world.meshes]
    assert OFFICE.read_text() == dump_world(world)


BAD = {
    "misspelt key": ('center = [3.0, 2.0]\nscael = 2.0\n', "mesh[0].scael: unknown key (did you mean 'scale'?)"),
    "no centre": ('', "mesh[0].center: required key is missing"),
    "scale zero": ('center = [3.0, 2.0]\nscale = 0.0\n', "mesh[0].scale: must be > 0"),
    "scale huge": ('center = [3.0, 2.0]\nscale = 5000.0\n', "mesh[0].scale: must lie in [0.001, 1000]"),
    "surface": ('center = [3.0, 2.0]\nsurface = "velvet"\n', "mesh[0].surface: must be one of"),
    "outside": ('center = [7.8, 2.0]\n', "mesh[0].center: footprint reaches outside the arena"),
    "too tall": ('center = [3.0, 2.0]\nscale = 9.0\n', "mesh[0].scale: height 9 m is more than"),
    "task on it": ('center = [0.4, 0.4]\n', "task[0].start: inside or within 0.36 m of mesh[0]"),
}


@pytest.mark.parametrize("kind", sorted(BAD))
def test_bad_mesh_entries_are_one_line_each(kind, tmp_path):
    write_prism(tmp_path / "thing.obj", [(0, 0), (0.3, 0), (0.3, 0.3), (0, 0.3)], 1.0)
    entry, needle = BAD[kind]
    path = mesh_world(tmp_path, entry)
    problems = world_problems(path)
    assert any(needle in p for p in problems), problems
    assert all(p.startswith(f"{path}: ") and "\n" not in p for p in problems)
    with pytest.raises(UserError):
        load_world(path)


def _open_box(path):
    box = trimesh.creation.box((0.3, 0.3, 1.0))
    box.apply_translation((0, 0, 0.5))
    box.update_faces(np.arange(len(box.faces)) != 0)  # one triangle missing: a hole
    path.write_text(trimesh.exchange.obj.export_obj(box))


BAD_FILES = {
    "missing": (lambda p: None, "mesh file not found"),
    "format": (lambda p: p.write_text("solid"), "unknown mesh format"),
    "garbage": (lambda p: p.write_bytes(b"\x00\xff" * 100), "mesh"),
    "open": (_open_box, "not watertight"),
    "too big": (lambda p: p.touch() or os.truncate(p, 10_000_001), "10 MB"),  # sparse: no disk used
    "floating": (lambda p: write_prism(p, [(0, 0), (1, 0), (1, 1), (0, 1)], 0.3), "does not reach the sonar plane"),
}


@pytest.mark.parametrize("kind", sorted(BAD_FILES))
def test_bad_mesh_files_are_one_line_naming_the_key_and_file(kind, tmp_path):
    make, needle = BAD_FILES[kind]
    name = "thing.3ds" if kind == "format" else "thing.obj"
    make(tmp_path / name)
    path = mesh_world(tmp_path, 'center = [3.0, 2.0]\n', name)
    [problem] = world_problems(path)
    assert problem.startswith(f"{path}: mesh[0].file: ") and needle in problem and "\n" not in problem, problem


def test_a_mesh_over_the_triangle_budget_is_refused(tmp_path, monkeypatch):
    write_prism(tmp_path / "thing.obj", [(0, 0), (0.3, 0), (0.3, 0.3), (0, 0.3)], 1.0)
    monkeypatch.setattr(mesh_module, "MAX_FACES", 4)
    mesh_module._read_version.cache_clear()
    [problem] = world_problems(mesh_world(tmp_path, 'center = [3.0, 2.0]\n'))
    assert "triangles, a mesh obstacle has at most 4" in problem
    mesh_module._read_version.cache_clear()


def test_an_edited_mesh_file_is_another_world_for_the_results_file(tmp_path):
    mesh = write_prism(tmp_path / "thing.obj", [(0, 0), (0.3, 0), (0.3, 0.3), (0, 0.3)], 1.0)
    path = mesh_world(tmp_path, 'center = [3.0, 2.0]\n')
    first = Job(load_world(path), 0, EpisodeOptions()).key
    write_prism(mesh, [(0, 0), (0.4, 0), (0.4, 0.3), (0, 0.3)], 1.0)
    assert Job(load_world(path), 0, EpisodeOptions()).key != first


def _make_meshes():
    spec = importlib.util.spec_from_file_location("make_meshes", worlds_dir().parent / "tools" / "make_meshes.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_tools_make_meshes_reproduces_the_shipped_files():
    module = _make_meshes()
    assert module.main(["--check"]) == 0
    for name, (make, title) in module.MESHES.items():
        assert module.obj_text(make(), title) == (worlds_dir() / "meshes" / name).read_text()


@pytest.mark.parametrize("name", ["chair.obj", "table.obj"])
def test_the_obj_depends_on_the_surface_not_on_its_triangles(name):
    """Issue 24: another engine version's triangles (each face split in four, faces
    shuffled and rotated) and float noise (10 nm) give the same bytes."""
    module = _make_meshes()
    make, title = module.MESHES[name]
    mesh = make().subdivide()
    order = np.random.default_rng(0).permutation(len(mesh.faces))
    other = trimesh.Trimesh(mesh.vertices + 1e-8, np.roll(mesh.faces[order], 1, axis=1), process=False)
    text = (worlds_dir() / "meshes" / name).read_text()
    assert module.obj_text(other, title) == text
    shipped = trimesh.load(worlds_dir() / "meshes" / name, process=False)
    assert module.obj_text(shipped, title) == text and shipped.is_volume
