"""Hypothesis: broken world documents are all rejected with a one-line UserError.

Each example starts from the valid base document and breaks it (drops a
required key, adds an unknown key, puts a wrong type, NaN or inf, a value
<= 0, moves an object, start or goal out of the arena), or is garbage
outright (random bytes, random text, a truncated file). Whatever it is,
load_world must raise UserError (never another exception) naming the file.
"""
from __future__ import annotations

import contextlib
import math
import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from worlddocs import base_doc, drop, put, to_toml

from bulletnav.core.world.loader import dump_world, load_world, parse_world, text_problems, world_problems
from bulletnav.core.world.model import Box, Cylinder, Task, World
from bulletnav.errors import UserError

N = 2  # base_doc() has two boxes, two cylinders, two tasks
REQUIRED = ([("name",), ("arena",), ("task",)]
            + [("box", i, k) for i in range(N) for k in ("center", "size")]
            + [("cylinder", i, k) for i in range(N) for k in ("center", "radius", "height")]
            + [("task", i, k) for i in range(N) for k in ("start", "goal")])
TABLES = [(), *[(t, i) for t in ("box", "cylinder", "task") for i in range(N)]]
KNOWN = {"name", "description", "arena", "walls", "box", "cylinder", "task", "center", "size",
         "yaw", "surface", "radius", "height", "start", "goal"}
POSITIVE = ([("arena", j) for j in range(2)] + [("box", i, "size", j) for i in range(N) for j in range(3)]
            + [("cylinder", i, k) for i in range(N) for k in ("radius", "height")])
NUMBERS = (POSITIVE + [("box", i, "center", j) for i in range(N) for j in range(2)]
           + [("box", i, "yaw") for i in range(N)]
           + [("cylinder", i, "center", j) for i in range(N) for j in range(2)]
           + [("task", i, "start", j) for i in range(N) for j in range(3)]
           + [("task", i, "goal", j) for i in range(N) for j in range(2)])
VECTORS = ([("arena",)] + [("box", i, k) for i in range(N) for k in ("center", "size")]
           + [("cylinder", i, "center") for i in range(N)]
           + [("task", i, k) for i in range(N) for k in ("start", "goal")])
STRINGS = [("name",), ("description",)] + [(t, i, "surface") for t in ("box", "cylinder") for i in range(N)]

not_a_number = st.one_of(st.booleans(), st.text(max_size=6), st.lists(st.floats(0, 9), max_size=3),
                         st.dictionaries(st.sampled_from(["a", "x"]), st.integers(0, 9), max_size=2))
not_a_string = st.one_of(st.booleans(), st.integers(), st.floats(allow_nan=False),
                         st.lists(st.integers(0, 9), max_size=2))
far = st.one_of(st.floats(-1e6, -0.5), st.floats(8.6, 1e6), st.sampled_from([1e300, -1.7e308, 1.7e308]))


def _unknown_key():
    key = st.text(min_size=1, max_size=8).filter(lambda k: k not in KNOWN)
    return st.tuples(st.sampled_from(TABLES), key, st.integers()).map(
        lambda t: put(t[0] + (t[1],), t[2]))


def _bad_vector():
    return st.one_of(
        st.tuples(st.sampled_from(VECTORS), not_a_number.filter(lambda v: not isinstance(v, list))),
        st.tuples(st.sampled_from(VECTORS), st.lists(st.floats(0.5, 1.0), max_size=6)
                  .filter(lambda v: len(v) not in (2, 3))),
    ).map(lambda t: put(*t))


def _moved_out():
    objects = st.tuples(st.sampled_from([(t, i, "center") for t in ("box", "cylinder") for i in range(N)]),
                        st.tuples(far, st.floats(0.0, 6.0)).map(list))
    points = st.tuples(st.sampled_from([("task", i, "goal") for i in range(N)]),
                       st.tuples(st.floats(0.0, 8.0), far).map(list))
    starts = st.tuples(st.sampled_from([("task", i, "start") for i in range(N)]),
                       st.tuples(far, far, st.floats(-180, 180)).map(list))
    return st.one_of(objects, points, starts).map(lambda t: put(*t))


EDITS = st.one_of(
    st.sampled_from(REQUIRED).map(drop),
    _unknown_key(),
    st.tuples(st.sampled_from(NUMBERS), not_a_number).map(lambda t: put(*t)),
    st.tuples(st.sampled_from(NUMBERS), st.sampled_from([math.nan, math.inf, -math.inf])).map(lambda t: put(*t)),
    st.tuples(st.sampled_from(POSITIVE), st.floats(-1e3, 0.0)).map(lambda t: put(*t)),
    st.tuples(st.sampled_from(STRINGS), not_a_string).map(lambda t: put(*t)),
    st.text(max_size=8).filter(lambda s: s not in ("corrugated", "smooth"))
    .map(lambda s: put(("box", 0, "surface"), s)),
    st.text(max_size=8).filter(lambda s: not s or not set(s) <= set("abcdefghijklmnopqrstuvwxyz0123456789-"))
    .map(lambda s: put(("name",), s)),
    st.sampled_from([("walls",)]).map(lambda p: put(p, "yes")),
    st.sampled_from(["box", "cylinder", "task"]).map(lambda k: put((k,), 7)),
    _bad_vector(),
    _moved_out(),
)


def _document_text(edits) -> str:
    doc = base_doc()
    for edit in edits:
        # an earlier edit may have removed or replaced what this one aims at
        with contextlib.suppress(KeyError, TypeError, IndexError):
            edit(doc)
    return to_toml(doc)


def _truncated():
    text = to_toml(base_doc())
    return st.integers(0, text.index("[[") - 1).map(lambda k: text[:k])  # no tasks left


CONTENT = st.one_of(
    st.lists(EDITS, min_size=1, max_size=3).map(_document_text).map(str.encode),
    st.binary(max_size=300),
    st.text(max_size=300).map(str.encode),
    _truncated().map(str.encode),
)


@pytest.mark.filterwarnings("error")  # a numpy overflow warning would be a second stderr line
@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(content=CONTENT)
def test_broken_documents_are_rejected_cleanly(content):
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "fuzz world.toml"
        path.write_bytes(content)
        with pytest.raises(UserError) as err:
            load_world(path)
        message = str(err.value)
        assert message.startswith(f"{path}: ") and len(message.splitlines()) == 1, message
        problems = world_problems(path)
        assert problems and all(p.startswith(f"{path}: ") and len(p.splitlines()) == 1 for p in problems)


def test_base_document_itself_is_valid(tmp_path):
    """The mutations above break a document that is valid to begin with."""
    path = tmp_path / "base.toml"
    path.write_text(to_toml(base_doc()))
    assert world_problems(path) == []


# ---- valid worlds: dump_world and parse_world agree -------------------------------

def _world(draw_arena, boxes, cylinders, tasks, walls, description):
    ax, ay = draw_arena
    return World(name="rt-1", arena=(ax, ay), walls=walls, description=description,
                 boxes=tuple(Box((1 + fx * (ax - 2), 1 + fy * (ay - 2)), size, yaw) for fx, fy, size, yaw in boxes),
                 cylinders=tuple(Cylinder((0.5 + fx * (ax - 1), 0.5 + fy * (ay - 1)), r, h, s)
                                 for fx, fy, r, h, s in cylinders),
                 tasks=tuple(Task((fx * ax, fy * ay, th), (gx * ax, gy * ay)) for fx, fy, th, gx, gy in tasks))


unit = st.floats(0.0, 1.0)
WORLDS = st.builds(
    _world,
    st.tuples(st.floats(2.0, 20.0), st.floats(2.0, 20.0)),
    st.lists(st.tuples(unit, unit, st.tuples(*[st.floats(0.01, 1.0)] * 3), st.floats(-7.0, 7.0)), max_size=3),
    st.lists(st.tuples(unit, unit, st.floats(0.01, 0.5), st.floats(0.01, 2.0),
                       st.sampled_from(["corrugated", "smooth"])), max_size=3),
    st.lists(st.tuples(unit, unit, st.floats(-4.0, 4.0), unit, unit), min_size=1, max_size=3),
    st.booleans(),
    st.text(max_size=20),
)


@pytest.mark.filterwarnings("error")
@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.filter_too_much])
@given(world=WORLDS)
def test_dump_parses_back_to_the_same_world(world):
    text = dump_world(world)
    problems = text_problems(text, "rt.toml")
    # random tasks may sit near objects (their start or the tricycle's footprint there),
    # or have their goal on their start
    assume(not any(why in p for p in problems
                   for why in ("robot's clearance", "goal tolerance", "tricycle's footprint")))
    assert problems == []
    again = parse_world(text, "rt.toml")
    assert dump_world(again) == text and parse_world(dump_world(again), "x") == again
    assert again.description == world.description and again.walls == world.walls
    flat = lambda w: np.array([v for b in w.boxes for v in (*b.center, *b.size, b.yaw)]  # noqa: E731
                              + [v for t in w.tasks for v in (*t.start, *t.goal)])
    assert np.allclose(flat(again), flat(world), rtol=0, atol=1e-6)
