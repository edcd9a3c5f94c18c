"""Recordings of real PyBullet episodes: each rear wheel's slip as series, units in every
series name, paths that grow with time, and what two recordings of one episode share."""
from __future__ import annotations

import subprocess
import sys
from collections import defaultdict
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import rerun as rr

from bulletnav.core.robot.kinematics import TricycleParams
from bulletnav.core.world.model import Box, Task, World
from bulletnav.record.episode import EpisodeRecorder, recording_id
from bulletnav.runner.episode import run_episode
from bulletnav.runner.options import EpisodeOptions
from patience import HUNG

RERUN_CLI = Path(sys.executable).with_name("rerun")
WORLD = World("slip-box", (6.0, 4.0), boxes=(Box((4.5, 3.2), (0.6, 0.4, 0.5)),),
              tasks=(Task((0.8, 1.0, 0.0), (5.0, 1.6)),))
LAB = EpisodeOptions(navigator="teacher", robot="tricycle", dynamics="bullet", sonar="ideal",
                     pose="odometry", max_steps=45)
UNITS = ("_m", "_deg", "_rad_per_s", "_m_per_s")


def record(path: Path, opts: EpisodeOptions = LAB):
    recorder = EpisodeRecorder(path, WORLD, "tricycle", 0, opts.seed)
    steps = run_episode(WORLD, 0, opts, recorder=recorder).steps
    return steps, read(path)


def read(path: Path) -> dict[str, list]:
    out = defaultdict(list)
    for chunk in rr.chunk.RrdReader(path).store().stream():
        out[chunk.entity_path.lstrip("/")].append(chunk)
    return out


def column(chunks, name: str) -> np.ndarray:
    rows = []
    for c in chunks:
        if c.is_static:
            continue
        b = c.to_record_batch()
        rows += zip(b.column("step").to_pylist(), b.column(name).to_pylist(), strict=True)
    return np.array([v for _, v in sorted(rows, key=lambda r: r[0])], dtype=object)


def scalars(ents, entity: str) -> np.ndarray:
    return np.array([v[0] for v in column(ents[entity], "Scalars:scalars")], float)


@pytest.fixture(scope="module")
def slipping(tmp_path_factory):
    return record(tmp_path_factory.mktemp("rec") / "slip.rrd")


def test_each_rear_wheel_has_commanded_encoder_and_floor_travel_and_its_slip(slipping):
    steps, ents = slipping
    r = TricycleParams().wheel_radius
    for side in ("left", "right"):
        commanded, encoder, ground, slip = (scalars(ents, f"series/slip/{side}/{name}_m")
                                            for name in ("commanded", "encoder", "ground", "slip"))
        assert len(commanded) == len(steps)
        want = np.array([s.robot_state[f"encoder_{side}"] for s in steps]) * r
        assert np.allclose(encoder, want) and np.allclose(slip, encoder - ground)
        assert np.allclose(commanded, encoder, rtol=0.01, atol=0.002)  # the velocity loop follows its command
        assert encoder[-1] > 1.0 and 0 < slip[-1] < 0.05 * encoder[-1]  # the tyre rolls short, a little
    # the two wheels' floor travel average to the rear axle's path (the robot drives forward)
    true = np.array([(0.8, 1.0)] + [(s.true_pose.x, s.true_pose.y) for s in steps])
    axle = np.hypot(*np.diff(true, axis=0).T).sum()
    mean_floor = (scalars(ents, "series/slip/left/ground_m")[-1] + scalars(ents, "series/slip/right/ground_m")[-1]) / 2
    assert mean_floor == pytest.approx(axle, rel=0.01)


def test_without_slip_the_encoders_match_the_floor(tmp_path):
    _, ents = record(tmp_path / "grip.rrd", replace(LAB, slip=False))  # SlipParams.off(): ideal grip
    for side in ("left", "right"):
        encoder = scalars(ents, f"series/slip/{side}/encoder_m")
        assert abs(scalars(ents, f"series/slip/{side}/slip_m")[-1]) < 0.01 * encoder[-1]


def test_every_series_carries_its_unit(slipping):
    _, ents = slipping
    series = [p for p in ents if p.startswith("series/")]
    assert len(series) >= 17
    for path in series:
        assert path.endswith(UNITS), path
        [names] = [c.to_record_batch().column("SeriesLines:names").to_pylist()[0]
                   for c in ents[path] if c.is_static]
        assert len(names) == 1 and "[" in names[0] and names[0].endswith("]"), (path, names)


def test_paths_grow_one_segment_per_step(slipping):
    steps, ents = slipping
    for entity, pose in (("world/odometry/true_path", "true_pose"), ("world/odometry/odom_path", "odom_pose")):
        strips = column(ents[entity], "LineStrips3D:strips")
        assert len(strips) == len(steps)  # a row per step, not one static line
        ends = np.array([np.array(row[0])[-1, :2] for row in strips])
        starts = np.array([np.array(row[0])[0, :2] for row in strips])
        want = np.array([(getattr(s, pose).x, getattr(s, pose).y) for s in steps])
        assert np.allclose(ends, want, atol=1e-5)
        assert np.allclose(starts[1:], want[:-1], atol=1e-5) and np.allclose(starts[0], (0.8, 1.0))


def test_the_scene_draws_the_path_up_to_the_time_cursor(tmp_path):
    """The scene view overrides the paths' visible time range: from the start to the cursor,
    on both timelines, so every segment logged so far is drawn."""
    path = tmp_path / "bp.rrd"
    record(path, replace(LAB, max_steps=5))
    reader = rr.chunk.RrdReader(path)
    ranges = {}
    for chunk in reader.store(store=reader.blueprints()[0]).stream():
        batch = chunk.to_record_batch()
        if "VisibleTimeRanges:ranges" in batch.schema.names and "/ViewContents/overrides/" in chunk.entity_path:
            entity = chunk.entity_path.split("/ViewContents/overrides/")[1].removesuffix("/visualizers")
            ranges[entity] = batch.column("VisibleTimeRanges:ranges").to_pylist()[0]
    assert set(ranges) == {"world/odometry/true_path", "world/odometry/odom_path"}
    for spans in ranges.values():
        assert [s["timeline"] for s in spans] == ["step", "sim_time"]
        assert all(s["range"] == {"start": None, "end": 0} for s in spans)  # infinite start, the cursor


def test_two_recordings_of_one_episode_have_equal_content_and_no_clock(tmp_path):
    a, b = tmp_path / "a.rrd", tmp_path / "b.rrd"
    short = replace(LAB, max_steps=12)
    record(a, short)
    record(b, short)
    for path in (a, b):
        [entry] = rr.chunk.RrdReader(path).recordings()
        assert entry.recording_id == recording_id(WORLD, "tricycle", 0, 0)
    props = [c.to_record_batch().schema.names for c in read(a)["__properties"]]
    assert not any("start_time" in name for names in props for name in names)  # no wall clock
    assert content(a) == content(b)
    done = subprocess.run([str(RERUN_CLI), "rrd", "compare", str(a), str(b)], capture_output=True, text=True,
                          timeout=HUNG)
    assert done.returncode == 0, done.stdout + done.stderr
    # README "Recordings": rerun 0.41 stamps rows and chunks with time-based ids and the blueprint
    # with a random store id, so the bytes differ. If this starts failing, rerun allows it: update README.
    assert a.read_bytes() != b.read_bytes()


def content(path: Path) -> list:
    """Every chunk's entity and data, without rerun's row and chunk ids."""
    out = []
    for chunk in rr.chunk.RrdReader(path).store().stream():
        batch = chunk.to_record_batch()
        keep = [n for n in batch.schema.names if n != "rerun.controls.RowId"]
        out.append((chunk.entity_path, [(n, batch.column(n).to_pylist()) for n in keep]))
    return sorted(out, key=repr)
