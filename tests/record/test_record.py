"""bulletnav/record/episode.py: episode recordings read back with rerun's own reader.

The records come from a real short motion (KinematicTricycle with noisy dead
reckoning, analytic sonar ranges and rays: tests/record/record_drive.py).
"""
from __future__ import annotations

import math
import subprocess
import sys
import warnings
from collections import defaultdict
from pathlib import Path

import numpy as np
import pytest
import rerun as rr
from record_drive import MAX_RANGE, drive, lab_world

from bulletnav.core.interfaces import N_SECTORS, SECTOR_WIDTH
from bulletnav.core.robot.kinematics import TricycleParams, sonar_xy
from bulletnav.errors import UserError
from bulletnav.record.episode import EpisodeRecorder, recording_id
from patience import HUNG

RERUN_CLI = Path(sys.executable).with_name("rerun")


def read(path: Path) -> dict[str, list]:
    """Entity path (without the leading /) -> its chunks."""
    out = defaultdict(list)
    for chunk in rr.chunk.RrdReader(path).store().stream():
        out[chunk.entity_path.lstrip("/")].append(chunk)
    return out


def temporal(chunks) -> list:
    return [c for c in chunks if not c.is_static]


def steps_of(chunks) -> list[int]:
    return sorted(s for c in temporal(chunks) for s in c.to_record_batch().column("step").to_pylist())


def column(chunks, name: str) -> list:
    """A temporal component's rows, in step order."""
    rows = []
    for c in temporal(chunks):
        b = c.to_record_batch()
        rows += zip(b.column("step").to_pylist(), b.column(name).to_pylist(), strict=False)
    return [v for _, v in sorted(rows, key=lambda r: r[0])]


def record(path: Path, records, outcome="success", robot="tricycle", world=None, seed=0) -> Path:
    rec = EpisodeRecorder(path, world or lab_world(), robot, 0, seed)
    for r in records:
        rec.record_step(r)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # rerun reports bad data as warnings: fail on them
        return rec.close(outcome)


@pytest.fixture(scope="module")
def tricycle_run():
    return drive(lab_world(), 0, 40)


@pytest.fixture(scope="module")
def tricycle_file(tmp_path_factory, tricycle_run):
    return record(tmp_path_factory.mktemp("rec") / "ep.rrd", tricycle_run, outcome="collision")


def test_rrd_verify_reports_one_file(tricycle_file):
    done = subprocess.run([str(RERUN_CLI), "rrd", "verify", str(tricycle_file)],
                          capture_output=True, text=True, timeout=HUNG)
    assert done.returncode == 0
    assert "1 file verified" in done.stdout + done.stderr


def test_one_recording_with_ids_and_a_blueprint(tricycle_file):
    reader = rr.chunk.RrdReader(tricycle_file)
    [entry] = reader.recordings()
    assert entry.application_id == "bulletnav"
    assert entry.recording_id == recording_id(lab_world(), "tricycle", 0, 0)
    assert len(reader.blueprints()) == 1


def test_blueprint_lays_out_scene_bars_series_and_log(tricycle_file):
    reader = rr.chunk.RrdReader(tricycle_file)
    views = defaultdict(list)  # view class -> space origins
    for chunk in reader.store(store=reader.blueprints()[0]).stream():
        batch = chunk.to_record_batch()
        if "ViewBlueprint:class_identifier" in batch.schema.names:
            [kind] = batch.column("ViewBlueprint:class_identifier").to_pylist()[0]
            views[kind] += [o.lstrip("/") for o in batch.column("ViewBlueprint:space_origin").to_pylist()[0]]
    assert views["3D"] == ["world", "world"]  # the scene and the Fig. 12 sonar map
    assert sorted(views["BarChart"]) == ["net/context", "net/inputs", "net/outputs"]
    assert "series/drift" in views["TimeSeries"] and "series/steer" in views["TimeSeries"]
    assert views["TextLog"] == ["events"]


def test_entities_present(tricycle_file):
    ents = read(tricycle_file)
    for path in ("world/floor/outline", "world/walls", "world/objects/boxes", "world/objects/cylinders",
                 "world/task/start", "world/task/goal", "world/robot/sonar/arcs", "world/robot/sonar/rays",
                 "world/robot/sonar/lost", "world/odometry/ghost", "world/odometry/true_path",
                 "world/odometry/odom_path", "world/odometry/sonar_arcs", "net/inputs", "net/context",
                 "net/outputs", "series/drift/position_m", "series/steer/actual_deg", "series/steer/command_deg",
                 "series/wheels/left_rad_per_s", "series/wheels/right_rad_per_s", "series/clearance/nearest_m",
                 "events"):
        assert path in ents, path
    urdf_visuals = [p for p in ents if p.startswith("world/robot/pal_kar_tricycle/visual_geometries/")]
    assert len(urdf_visuals) >= 6  # deck, three wheels, fork, sonar


def test_world_is_static_and_robot_moves_every_step(tricycle_file, tricycle_run):
    ents = read(tricycle_file)
    n = len(tricycle_run)
    for path in ents:
        if path.startswith(("world/floor", "world/walls", "world/objects", "world/task", "world/robot/pal_kar")):
            assert all(c.is_static for c in ents[path]), path
    for path in ("transforms/robot_pose", "transforms/steering_joint", "world/odometry/ghost",
                 "world/robot/sonar/arcs", "net/outputs", "series/drift/position_m",
                 "world/odometry/true_path", "world/odometry/odom_path"):
        assert steps_of(ents[path]) == list(range(n)), path


def test_robot_pose_and_steering_follow_the_records(tricycle_file, tricycle_run):
    ents = read(tricycle_file)
    trans = np.array([t[0] for t in column(ents["transforms/robot_pose"], "Transform3D:translation")])
    true = np.array([tuple(r.true_pose) for r in tricycle_run])
    assert np.allclose(trans[:, :2], true[:, :2], atol=1e-5)
    assert np.allclose(trans[:, 2], TricycleParams().wheel_radius)  # base_link is at axle height
    assert set(sum(column(ents["transforms/robot_pose"], "Transform3D:child_frame"), [])) == {"base_link"}
    quat = np.array([q[0] for q in column(ents["transforms/steering_joint"], "Transform3D:quaternion")])
    steer = np.array([r.robot_state["steer"] for r in tricycle_run])
    assert np.allclose(2 * np.arctan2(quat[:, 2], quat[:, 3]), steer, atol=1e-5)
    assert np.ptp(steer) > 0.1  # the joint really turned during the run
    ghost = np.array([t[0] for t in column(ents["world/odometry/ghost"], "Transform3D:translation")])
    odom = np.array([tuple(r.odom_pose) for r in tricycle_run])
    assert np.allclose(ghost[:, :2], odom[:, :2], atol=1e-5)
    assert not np.allclose(odom[:, :2], true[:, :2], atol=1e-3)  # the dead reckoning drifted


def test_arcs_lie_at_the_measured_ranges(tricycle_file, tricycle_run):
    """Each finite range is one 15 deg arc at that distance from the true sonar head,
    spanning its sector measured from the believed goal direction."""
    arcs = column(read(tricycle_file)["world/robot/sonar/arcs"], "LineStrips3D:strips")
    goal = lab_world().tasks[0].goal
    for k in (0, len(tricycle_run) // 2, len(tricycle_run) - 1):
        r = tricycle_run[k]
        finite = np.flatnonzero(np.isfinite(r.ranges))
        assert len(arcs[k]) == len(finite)
        sx, sy = sonar_xy(r.true_pose, TricycleParams())
        believed = math.atan2(goal[1] - r.odom_pose.y, goal[0] - r.odom_pose.x) - r.odom_pose.theta
        for strip, sector in zip(arcs[k], finite, strict=False):
            pts = np.array(strip)
            assert np.allclose(np.hypot(pts[:, 0] - sx, pts[:, 1] - sy), r.ranges[sector], atol=1e-4)
            start = math.atan2(pts[0, 1] - sy, pts[0, 0] - sx)
            want = r.true_pose.theta + believed + sector * SECTOR_WIDTH
            assert abs(math.remainder(start - want, 2 * math.pi)) < 1e-4
    assert len(tricycle_run[0].ranges) == N_SECTORS


def test_rays_and_lost_echoes(tricycle_file, tricycle_run):
    ents = read(tricycle_file)
    rays = column(ents["world/robot/sonar/rays"], "LineStrips3D:strips")
    lost = column(ents["world/robot/sonar/lost"], "Points3D:positions")
    colors = column(ents["world/robot/sonar/rays"], "LineStrips3D:colors")
    n_lost = 0
    for k, r in enumerate(tricycle_run):
        assert len(rays[k]) == len(r.rays.echo)
        # lost = met an object (stopped short of the full range) but no echo came back
        hit = np.linalg.norm(r.rays.ends - r.rays.origins, axis=1) < MAX_RANGE - 1e-6
        want = r.rays.ends[hit & ~r.rays.echo]
        assert np.allclose(np.array(lost[k] or np.zeros((0, 3))).reshape(-1, 3), want, atol=1e-5)
        assert len(set(np.array(colors[k])[hit & ~r.rays.echo])) <= 1
        n_lost += len(want)
    assert n_lost > 0  # the smooth box and cylinder lose pings


def test_net_bars_hold_the_activations(tricycle_file, tricycle_run):
    ents = read(tricycle_file)
    for name in ("inputs", "context", "outputs"):
        rows = column(ents[f"net/{name}"], "BarChart:values")
        for k in (0, len(tricycle_run) - 1):
            buf = rows[k][0]["buffer"]
            assert rows[k][0]["shape"] == [len(getattr(tricycle_run[k], name))]
            assert np.allclose(buf, getattr(tricycle_run[k], name), atol=1e-6)


def test_events_and_outcome(tricycle_file, tricycle_run):
    texts = sum(column(read(tricycle_file)["events"], "TextLog:text"), [])
    assert texts[-1].startswith("outcome: collision after")
    assert ("collision" in texts[0]) == (tricycle_run[-1].event == "collision")


def test_point_robot_recording(tmp_path):
    run = drive(lab_world(), 1, 15, robot_kind="point", dt=1.0)
    path = record(tmp_path / "point.rrd", run, outcome="failure", robot="point")
    ents = read(path)
    assert steps_of(ents["world/robot/body"]) == list(range(len(run)))
    assert not any(p.startswith("world/robot/pal_kar") for p in ents)
    assert "transforms/robot_pose" not in ents


def test_failed_write_leaves_nothing(tmp_path, tricycle_run, monkeypatch):
    import bulletnav.record.episode as record_mod

    def broken(*_):
        raise RuntimeError("disk full")
    monkeypatch.setattr(record_mod, "send_net", broken)
    rec = EpisodeRecorder(tmp_path / "x.rrd", lab_world(), "tricycle", 0, 0)
    for r in tricycle_run:
        rec.record_step(r)
    with pytest.raises(RuntimeError, match="disk full"):
        rec.close("success")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("kwargs, message", [
    ({"robot_kind": "car"}, "robot kind"),
    ({"task_index": 5}, "no task 5"),
    ({"path": "x.txt"}, "must end in .rrd"),
    ({"path": "missing/x.rrd"}, "does not exist"),
])
def test_bad_arguments(tmp_path, kwargs, message):
    args = {"path": "x.rrd", "world": lab_world(), "robot_kind": "tricycle", "task_index": 0, "seed": 0}
    args.update(kwargs)
    args["path"] = tmp_path / args["path"]
    with pytest.raises(ValueError, match=message):
        EpisodeRecorder(**args)


def test_empty_episode_and_double_close(tmp_path, tricycle_run):
    rec = EpisodeRecorder(tmp_path / "e.rrd", lab_world(), "tricycle", 0, 0)
    with pytest.raises(ValueError, match="at least one step"):
        rec.close("failure")
    assert not (tmp_path / "e.rrd").exists()
    with pytest.raises(RuntimeError, match="already closed"):
        rec.close("failure")


def test_recording_id_is_deterministic():
    w = lab_world()
    assert recording_id(w, "tricycle", 0, 0) == recording_id(w, "tricycle", 0, 0)
    assert len({recording_id(w, "tricycle", 0, 0), recording_id(w, "tricycle", 0, 1),
                recording_id(w, "tricycle", 1, 0), recording_id(w, "point", 0, 0)}) == 4


def test_urdf_without_a_steering_joint_is_refused(tmp_path):
    from bulletnav.resources import urdf_path
    text = urdf_path().read_text().replace("steering_joint", "front_pivot")
    bad = tmp_path / "pivot.urdf"
    bad.write_text(text)
    # the robot file is read for the recorded body's dimensions first (core/robot/urdf_model.py)
    with pytest.raises(UserError, match="lacks the joint\\(s\\) steering_joint"):
        EpisodeRecorder(tmp_path / "x.rrd", lab_world(), "tricycle", 0, 0, urdf=bad)
