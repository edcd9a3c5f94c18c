"""Strict world files (docs/spec.md §1): TOML text <-> World. Pure stdlib + numpy
(and trimesh for the files of [[mesh]] entries: core/world/meshes.py).

parse_world(text, source) and load_world(path) give a World or raise UserError;
world_problems(path) / text_problems(text, source) list every problem found,
each one line `FILE: table[index].key: what is wrong`; dump_world(world) writes
the layout of docs/spec.md §1.4 back (degrees, 6 decimals, fixed key order).

Checking goes on after a problem wherever it can, so one run of
`bulletnav world check` shows everything wrong with a file.
"""
from __future__ import annotations

import functools
import math
import tomllib
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any, TypeVar

import numpy as np

from bulletnav.core.geometry import (
    Shapes2D,
    clearance,
    distance_to_boxes,
    distance_to_cylinders,
    distance_to_polygons,
)
from bulletnav.core.world import fields as rules
from bulletnav.core.world.meshes import mesh_bytes_problem, read_mesh_entry, triangles_problem
from bulletnav.core.world.model import ROBOT_CLEARANCE, Box, Cylinder, Mesh, Task, World
from bulletnav.core.world.start_pose import footprint_problem
from bulletnav.errors import UserError, one_line
from bulletnav.fileio import read_input_bytes
from bulletnav.resources import worlds_dir

# [m] slack for edges and clearances: dump_world rounds to 6 decimals (1 um),
# which must not turn a world that touches the arena edge into a bad one.
EPS = 1e-6
_Obj = TypeVar("_Obj", Box, Cylinder, Mesh, Task)


# ---- reading files ----------------------------------------------------------

def world_path(text: str | Path) -> Path:
    """A world file as given, else the shipped world of that name (`lab-1-scattered` ->
    worlds/lab-1-scattered.toml): what every command and the Python API take as WORLD.
    The text as given when neither exists (the loader then says the file is missing)."""
    p = Path(text)
    if p.exists() and not p.is_dir():  # a FIFO or device too: the loader says why it is no world
        return p
    shipped = worlds_dir() / f"{text}.toml"
    return shipped if shipped.is_file() else p


def load_world(path: str | Path) -> World:
    """The World in a file, or UserError naming the file and its first problem."""
    problems, world = inspect_world(path)
    if problems:
        raise UserError(_summary(problems, str(path)))
    assert world is not None  # no problems: there is a World
    return world


def parse_world(text: str, source: str = "<string>") -> World:
    """The World in TOML text; source names it in messages."""
    problems, world = inspect_text(text, source)
    if problems:
        raise UserError(_summary(problems, source))
    assert world is not None  # no problems: there is a World
    return world


def world_problems(path: str | Path) -> list[str]:
    """Every problem of one file (empty list: the file is valid)."""
    return inspect_world(path)[0]


def text_problems(text: str, source: str = "<string>", folder: str | Path | None = None) -> list[str]:
    """Every problem of TOML text, e.g. a world about to be written ([[mesh]] files relative
    to `folder`, default the folder of `source`)."""
    return inspect_text(text, source, folder)[0]


def inspect_world(path: str | Path) -> tuple[list[str], World | None]:
    """(problems, World or None): never raises for a bad or unreadable file."""
    source = str(path)
    text, problem = _read_text(Path(path))
    if problem:
        return [one_line(f"{source}: {problem}")], None
    return inspect_text(text, source)


def inspect_text(text: str, source: str = "<string>", folder: str | Path | None = None,
                 ) -> tuple[list[str], World | None]:
    """(problems, World or None) of TOML text; [[mesh]] files are found relative to
    `folder` (default: the folder of `source`)."""
    if not text.strip():
        return [f"{source}: empty file, expected a TOML world (name, arena, [[task]])"], None
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        return [one_line(f"{source}: not TOML: {err}")], None
    except RecursionError:
        return [f"{source}: not TOML: arrays or tables nested too deeply"], None
    problems, world = _check_document(doc, source, Path(folder) if folder is not None else Path(source).parent)
    return [one_line(p) for p in problems], world


def _read_text(path: Path) -> tuple[str, str | None]:
    """(text, None) or ("", why the file cannot be read as UTF-8 text)."""
    try:
        data = read_input_bytes(path)
    except FileNotFoundError:
        return "", "file not found"
    except IsADirectoryError:
        return "", "is a directory, not a world file"
    except PermissionError:
        return "", "cannot read the file (permission denied)"
    except (OSError, ValueError) as err:  # ValueError: a NUL byte in the path
        return "", f"cannot read the file ({getattr(err, 'strerror', None) or err})"
    try:
        return data.decode("utf-8-sig"), None  # a BOM is harmless
    except UnicodeDecodeError as err:
        return "", f"not UTF-8 text (byte 0x{data[err.start]:02x} at offset {err.start})"


def _summary(problems: list[str], source: str) -> str:
    if len(problems) == 1:
        return problems[0]
    return f"{problems[0]} (and {len(problems) - 1} more; run `bulletnav world check {source}`)"


# ---- the document ------------------------------------------------------------

def _check_document(doc: dict[str, Any], source: str, folder: Path) -> tuple[list[str], World | None]:
    rep = rules.Report(source)
    rules.check_keys(rep, "", doc, rules.TOP_KEYS, rules.TOP_REQUIRED)
    name = rules.field(rep, "", doc, "name", rules.read_name)
    description = rules.field(rep, "", doc, "description", rules.read_string, "")
    arena = rules.field(rep, "", doc, "arena", rules.vector_reader(2, element=rules.read_arena_side))
    walls = rules.field(rep, "", doc, "walls", rules.read_bool, False)
    boxes = _objects(rep, doc, "box", _box)
    cylinders = _objects(rep, doc, "cylinder", _cylinder)
    tasks = _objects(rep, doc, "task", _task)
    if "task" not in doc or doc["task"] == []:
        rep.add("task", "at least one [[task]] is required")
    _check_counts(rep, doc)
    too_many = isinstance(doc.get("mesh"), list) and len(doc["mesh"]) > rules.MAX_MESHES
    too_large = None if too_many else mesh_bytes_problem(doc.get("mesh"), folder)
    if too_large is not None:
        rep.add("mesh", too_large)
    meshes = [] if too_many or too_large else _objects(rep, doc, "mesh",
                                                         functools.partial(read_mesh_entry, folder=folder))
    if (triangles := triangles_problem(meshes)) is not None:
        rep.add("mesh", triangles)
    if arena is not None:
        _check_heights(rep, arena, boxes, cylinders, meshes)
        _check_placement(rep, arena, bool(walls), boxes, cylinders, tasks, meshes)
    if rep.lines:
        return rep.lines, None
    # every None above came with a problem in rep.lines
    assert name is not None and arena is not None and walls is not None and description is not None
    world = World(name=name, arena=arena, boxes=tuple(b for _, b in boxes),
                  cylinders=tuple(c for _, c in cylinders), tasks=tuple(t for _, t in tasks),
                  walls=walls, description=description, source=source, meshes=tuple(m for _, m in meshes))
    return [], world


def _check_counts(rep: rules.Report, doc: dict[str, Any]) -> None:
    """At most MAX_OBJECTS boxes and cylinders and MAX_TASKS tasks."""
    count = {key: len(doc[key]) if isinstance(doc.get(key), list) else 0
             for key in ("box", "cylinder", "task")}
    if count["box"] + count["cylinder"] > rules.MAX_OBJECTS:
        rep.add("box, cylinder", f"{count['box']} boxes and {count['cylinder']} cylinders: a world "
                                 f"holds at most {rules.MAX_OBJECTS} objects")
    if count["task"] > rules.MAX_TASKS:
        rep.add("task", f"{count['task']} tasks: a world holds at most {rules.MAX_TASKS}")
    meshes = len(doc["mesh"]) if isinstance(doc.get("mesh"), list) else 0
    if meshes > rules.MAX_MESHES:
        rep.add("mesh", f"{meshes} meshes: a world holds at most {rules.MAX_MESHES}")


def _objects(rep: rules.Report, doc: dict[str, Any], key: str,
             build: Callable[[rules.Report, str, dict[str, Any]], _Obj | None]) -> list[tuple[int, _Obj]]:
    """[(index in the file, dataclass)] for the entries of [[key]] that are valid."""
    out = []
    for i, table in rules.tables(rep, doc, key):
        where = f"{key}[{i}]"
        rules.check_keys(rep, where, table, rules.TABLE_KEYS[key], rules.TABLE_REQUIRED[key])
        built = build(rep, where, table)
        if built is not None:
            out.append((i, built))
    return out


def _box(rep: rules.Report, where: str, t: dict[str, Any]) -> Box | None:
    center = rules.field(rep, where, t, "center", rules.vector_reader(2))
    size = rules.field(rep, where, t, "size", rules.vector_reader(3, element=rules.read_size))
    yaw = rules.field(rep, where, t, "yaw", rules.read_number, 0.0)
    surface = rules.field(rep, where, t, "surface", rules.read_surface, "corrugated")
    if center is None or size is None or yaw is None or surface is None:
        return None
    return Box(center, size, math.radians(yaw), surface)


def _cylinder(rep: rules.Report, where: str, t: dict[str, Any]) -> Cylinder | None:
    center = rules.field(rep, where, t, "center", rules.vector_reader(2))
    radius = rules.field(rep, where, t, "radius", rules.read_size)
    height = rules.field(rep, where, t, "height", rules.read_size)
    surface = rules.field(rep, where, t, "surface", rules.read_surface, "corrugated")
    if center is None or radius is None or height is None or surface is None:
        return None
    return Cylinder(center, radius, height, surface)


def _task(rep: rules.Report, where: str, t: dict[str, Any]) -> Task | None:
    start = rules.field(rep, where, t, "start", rules.vector_reader(3))
    goal = rules.field(rep, where, t, "goal", rules.vector_reader(2))
    if start is None or goal is None:
        return None
    length = math.hypot(goal[0] - start[0], goal[1] - start[1])
    if length < rules.MIN_TASK_LENGTH - EPS:
        rep.add(f"{where}.goal", f"{length:.3f} m from the start; a goal must be at least "
                                 f"{rules.MIN_TASK_LENGTH:g} m from it (the goal tolerance)")
        return None
    return Task((start[0], start[1], math.radians(start[2])), goal)


# ---- where things are ---------------------------------------------------------

def _check_heights(rep: rules.Report, arena: tuple[float, float], boxes: list[tuple[int, Box]],
                   cylinders: list[tuple[int, Cylinder]], meshes: list[tuple[int, Mesh]]) -> None:
    """Sizes stay within the arena: footprints by _check_placement, heights here."""
    top = max(arena)
    heights = ([(f"box[{i}].size[2]", b.size[2]) for i, b in boxes]
               + [(f"cylinder[{i}].height", c.height) for i, c in cylinders]
               + [(f"mesh[{i}].scale", m.height) for i, m in meshes])
    for where, h in heights:
        if h > top + EPS:
            rep.add(where, f"height {h:g} m is more than the arena's longer side ({top:g} m)")


def _check_placement(rep: rules.Report, arena: tuple[float, float], walls: bool, boxes: list[tuple[int, Box]],
                     cylinders: list[tuple[int, Cylinder]], tasks: list[tuple[int, Task]],
                     meshes: list[tuple[int, Mesh]]) -> None:
    """Objects inside the arena; starts and goals inside and clear of objects."""
    where_arena = f"the arena [0, {arena[0]:g}] x [0, {arena[1]:g}]"
    placed_boxes, placed_cylinders = [], []
    for i, box in boxes:
        bad = [c for c in box.corners() if not _inside(c, arena)]
        if bad:
            rep.add(f"box[{i}].center", f"footprint reaches outside {where_arena} "
                                        f"(corner at {_pt(bad[0])})")
        else:
            placed_boxes.append((i, box))
    for i, cyl in cylinders:
        x, y, r = cyl.center[0], cyl.center[1], cyl.radius
        if not (_inside((x - r, y - r), arena) and _inside((x + r, y + r), arena)):
            rep.add(f"cylinder[{i}].center", f"footprint (centre {_pt(cyl.center)}, radius "
                                             f"{r:g}) reaches outside {where_arena}")
        else:
            placed_cylinders.append((i, cyl))
    placed_meshes = []
    for i, mesh in meshes:
        bad = [tuple(v[:2]) for v in mesh.vertices if not _inside(v[:2], arena)]
        if bad:
            rep.add(f"mesh[{i}].center", f"footprint reaches outside {where_arena} (vertex at {_pt(bad[0])})")
        else:
            placed_meshes.append((i, mesh))
    _check_tasks(rep, arena, walls, placed_boxes, placed_cylinders, tasks, where_arena, placed_meshes)


def _check_tasks(rep: rules.Report, arena: tuple[float, float], walls: bool, boxes: list[tuple[int, Box]],
                 cylinders: list[tuple[int, Cylinder]], tasks: list[tuple[int, Task]], where_arena: str,
                 meshes: list[tuple[int, Mesh]]) -> None:
    world = World(name="check", arena=arena, boxes=tuple(b for _, b in boxes),
                  cylinders=tuple(c for _, c in cylinders), walls=walls, meshes=tuple(m for _, m in meshes))
    shapes = Shapes2D.from_world(world, walls=walls)
    labels = ([f"box[{i}]" for i, _ in boxes] + (_wall_labels(arena) if walls else [])
              + [f"cylinder[{i}]" for i, _ in cylinders] + [f"mesh[{i}]" for i, _ in meshes])
    for i, task in tasks:
        for key, xy in (("start", task.start[:2]), ("goal", task.goal)):
            if not _inside(xy, arena):
                rep.add(f"task[{i}].{key}", f"{_pt(xy)} lies outside {where_arena}")
            elif (_check_clear(rep, f"task[{i}].{key}", xy, shapes, labels) and key == "start"
                  and (why := footprint_problem(world, task, labels))):
                rep.add(f"task[{i}].start", why)


def _check_clear(rep: rules.Report, where: str, xy: tuple[float, float], shapes: Shapes2D,
                 labels: list[str]) -> bool:
    """A start or goal keeps ROBOT_CLEARANCE from every object (and wall); False if not."""
    p = np.array([xy], float)
    with np.errstate(over="ignore", invalid="ignore"):  # far-off points before the arena check
        d = float(clearance(shapes, p)[0])
        per_object = np.concatenate([distance_to_boxes(shapes, p)[0],
                                     distance_to_cylinders(shapes, p)[0], distance_to_polygons(shapes, p)[0]])
    if d < ROBOT_CLEARANCE - EPS:
        nearest = labels[int(np.argmin(per_object))]
        how = "inside it" if d <= 0 else f"{d:.3f} m from its edge"
        rep.add(where, f"inside or within {ROBOT_CLEARANCE:g} m of {nearest} "
                       f"(the robot's clearance): {_pt(xy)} is {how}")
        return False
    return True


def _wall_labels(arena: tuple[float, float]) -> list[str]:
    """Names of World.wall_boxes() in their order (south, north, west, east)."""
    ax, ay = arena
    return ["the wall at y = 0", f"the wall at y = {ay:g}", "the wall at x = 0",
            f"the wall at x = {ax:g}"]


def _inside(xy: tuple[float, float] | np.ndarray, arena: tuple[float, float]) -> bool:
    return -EPS <= xy[0] <= arena[0] + EPS and -EPS <= xy[1] <= arena[1] + EPS


def _pt(xy: tuple[float, ...] | np.ndarray) -> str:
    return f"({xy[0]:g}, {xy[1]:g})"


# ---- writing --------------------------------------------------------------------

def dump_world(world: World) -> str:
    """TOML in the layout of docs/spec.md §1.4: same World, same text; parses back to an equal
    World when its numbers have at most 6 decimals (degrees in the file)."""
    lines = [f"name = {rules.toml_string(world.name)}"]
    if world.description:
        lines.append(f"description = {rules.toml_string(world.description)}")
    lines += [f"arena = {_arr(world.arena)}", f"walls = {'true' if world.walls else 'false'}"]
    for b in world.boxes:
        lines += ["", "[[box]]", f"center = {_arr(b.center)}", f"size = {_arr(b.size)}",
                  f"yaw = {_num(math.degrees(b.yaw))}", f"surface = {rules.toml_string(b.surface)}"]
    for c in world.cylinders:
        lines += ["", "[[cylinder]]", f"center = {_arr(c.center)}", f"radius = {_num(c.radius)}",
                  f"height = {_num(c.height)}", f"surface = {rules.toml_string(c.surface)}"]
    for m in world.meshes:  # the file name as the world file gave it (relative to that file)
        lines += ["", "[[mesh]]", f"file = {rules.toml_string(m.file)}", f"center = {_arr(m.center)}",
                  f"scale = {_num(m.scale)}", f"yaw = {_num(math.degrees(m.yaw))}",
                  f"surface = {rules.toml_string(m.surface)}"]
    for t in world.tasks:
        start = (t.start[0], t.start[1], math.degrees(t.start[2]))
        lines += ["", "[[task]]", f"start = {_arr(start)}", f"goal = {_arr(t.goal)}"]
    return "\n".join(lines) + "\n"


def _num(x: float) -> str:
    r = round(float(x), 6)
    return repr(r if r != 0 else 0.0)  # no "-0.0"


def _arr(values: Iterable[float]) -> str:
    return "[" + ", ".join(_num(v) for v in values) + "]"
