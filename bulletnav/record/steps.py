"""An episode's StepRecords turned into rerun columns, one send per entity.

Sending every step with its own log call costs as much as the simulation
itself; columns cost microseconds per step (docs/decisions.md). So the
recorder keeps the records and sends them here, once, at the end.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import rerun as rr

from bulletnav.core.interfaces import N_SECTORS, SECTOR_WIDTH, StepRecord
from bulletnav.record.arrow import strips_column, tensor_rows

ARC_POINTS = 6  # points drawn along each 15 deg arc
ARC_COLOR = (255, 200, 0, 255)
BELIEVED_ARC_COLOR = (255, 140, 0, 200)
ECHO_RAY_COLOR = (80, 190, 255, 60)
LOST_RAY_COLOR = (255, 60, 60, 110)
MISS_RAY_COLOR = (150, 150, 150, 25)
LOST_POINT_COLOR = (255, 40, 40, 255)
TRUE_PATH, ODOM_PATH = "world/odometry/true_path", "world/odometry/odom_path"
GHOST_RAY_COLOR = (255, 0, 220, 220)  # a ray whose echo came back over a mirror (multipath ghost)
GHOST_ARC_COLOR = (255, 0, 220, 255)  # a sector whose range is such a ghost


@dataclass(frozen=True)
class Steps:
    """The records of one episode as arrays (n steps)."""
    step: np.ndarray  # (n,) int
    time: np.ndarray  # (n,) [s]
    true: np.ndarray  # (n, 3) x [m], y [m], theta [rad]
    odom: np.ndarray  # (n, 3)
    ranges: np.ndarray  # (n, 24) [m], inf = no echo
    clearance: np.ndarray  # (n,) [m]
    command: np.ndarray  # (n, 2)
    records: tuple[StepRecord, ...]

    @staticmethod
    def of(records: list[StepRecord]) -> Steps:
        if not records:
            raise ValueError("an episode recording needs at least one step")
        return Steps(
            step=np.array([r.step for r in records], np.int64),
            time=np.array([r.time for r in records], float),
            true=np.array([tuple(r.true_pose) for r in records], float),
            odom=np.array([tuple(r.odom_pose) for r in records], float),
            ranges=np.array([np.asarray(r.ranges, float) for r in records]).reshape(len(records), -1),
            clearance=np.array([r.clearance for r in records], float),
            command=np.array([tuple(r.command) for r in records], float).reshape(len(records), 2),
            records=tuple(records))

    def index(self, rows: np.ndarray | None = None) -> list[rr.TimeColumn]:
        """The two timelines (step sequence, simulated time) for all or some rows."""
        step, time = (self.step, self.time) if rows is None else (self.step[rows], self.time[rows])
        return [rr.TimeColumn("step", sequence=step), rr.TimeColumn("sim_time", duration=time)]

    def state(self) -> dict[str, np.ndarray]:
        """robot_state keys present in every record, as (n,) arrays."""
        keys = set.intersection(*(set(r.robot_state) for r in self.records))
        return {k: np.array([r.robot_state[k] for r in self.records], float) for k in sorted(keys)}


def _arcs(centres: np.ndarray, start: np.ndarray, ranges: np.ndarray, z: float):
    """Arcs (M, ARC_POINTS, 3) for the finite ranges, and how many belong to each step.

    centres (n, 2) [m]; start (n, 24) world angle [rad] where each sector begins.
    """
    frac = np.linspace(0.0, 1.0, ARC_POINTS)
    ang = start[..., None] + frac * SECTOR_WIDTH  # (n, 24, P)
    seen = np.isfinite(ranges)
    r = np.where(seen, ranges, 0.0)[..., None]  # inf x cos(90 deg) would be nan (and a warning)
    pts = np.stack([centres[:, None, None, 0] + r * np.cos(ang),
                    centres[:, None, None, 1] + r * np.sin(ang),
                    np.full(ang.shape, z)], axis=-1)
    return pts[seen], seen.sum(axis=1)


def send_sonar(rec: rr.RecordingStream, s: Steps, goal: tuple[float, float],
               sonar_true: np.ndarray, sonar_odom: np.ndarray, z: float) -> None:
    """Each step's 24 ranges as arcs (Fig. 12) around the true sonar and, as the robot
    itself perceived them, around the believed one; and the rays with lost echoes marked.

    Sector k begins k * 15 deg from the goal direction the robot computes from its
    believed pose, so on the true robot the arcs turn with the heading error.
    """
    goal_dir = np.arctan2(goal[1] - s.odom[:, 1], goal[0] - s.odom[:, 0])  # believed, world
    k = np.arange(N_SECTORS) * SECTOR_WIDTH
    believed_start = goal_dir[:, None] + k
    true_start = believed_start + (s.true[:, 2] - s.odom[:, 2])[:, None]
    rng = s.ranges[:, :N_SECTORS]
    for entity, centres, start, color in (
            ("world/robot/sonar/arcs", sonar_true, true_start, ARC_COLOR),
            ("world/odometry/sonar_arcs", sonar_odom, believed_start, BELIEVED_ARC_COLOR)):
        strips, lengths = _arcs(centres, start, rng, z)
        rec.send_columns(entity, indexes=s.index(), strict=True, columns=[strips_column(strips, lengths)])
        rec.log(entity, rr.LineStrips3D.from_fields(colors=[color], radii=[0.012]), static=True)
    _send_ghost_arcs(rec, s, sonar_true, true_start, z)
    _send_rays(rec, s)
    _send_ghost_rays(rec, s)


def _send_ghost_arcs(rec: rr.RecordingStream, s: Steps, centres: np.ndarray, start: np.ndarray, z: float) -> None:
    """The arcs of the sectors whose range is a multipath ghost, again in magenta."""
    flags = [r.ghost for r in s.records]
    if all(f is None for f in flags):
        return
    ghost = np.array([np.zeros(N_SECTORS, bool) if f is None else np.asarray(f, bool) for f in flags])
    strips, lengths = _arcs(centres, start, np.where(ghost, s.ranges[:, :N_SECTORS], np.inf), z)
    rec.send_columns("world/robot/sonar/ghost_arcs", indexes=s.index(), strict=True,
                     columns=[strips_column(strips, lengths)])
    rec.log("world/robot/sonar/ghost_arcs", rr.LineStrips3D.from_fields(colors=[GHOST_ARC_COLOR], radii=[0.016]),
            static=True)


def _send_ghost_rays(rec: rr.RecordingStream, s: Steps) -> None:
    """Ghost rays drawn along their whole path: from the transducer over each mirror to the
    object heard in it (magenta); SonarRays.path holds the bounce points."""
    rays = [r.rays for r in s.records]
    if all(r is None or r.ghost is None or r.path is None for r in rays):
        return
    strips, lengths = [], []
    for r in rays:
        if r is None or r.ghost is None or r.path is None or not np.any(r.ghost):
            lengths.append(0)
            continue
        rows = np.flatnonzero(r.ghost)
        pts = np.concatenate([r.origins[rows, None, :], r.path[rows]], axis=1)
        last = np.maximum(np.sum(np.isfinite(pts[..., 0]), axis=1) - 1, 0)
        filled = np.where(np.isfinite(pts), pts, pts[np.arange(len(rows)), last][:, None, :])
        strips.append(filled)
        lengths.append(len(rows))
    width = max((a.shape[1] for a in strips), default=2)
    strips = [np.concatenate([a, np.repeat(a[:, -1:], width - a.shape[1], axis=1)], axis=1) for a in strips]
    points = np.concatenate(strips) if strips else np.zeros((0, width, 3))
    rec.send_columns("world/robot/sonar/ghosts", indexes=s.index(), strict=True,
                     columns=[strips_column(points, np.array(lengths))])
    rec.log("world/robot/sonar/ghosts", rr.LineStrips3D.from_fields(colors=[GHOST_RAY_COLOR], radii=[0.01]),
            static=True)


def _send_rays(rec: rr.RecordingStream, s: Steps) -> None:
    """Rays coloured by what came back: echo (blue), lost echo (red, its end marked),
    nothing within range (faint grey).

    SonarRays has no hit flag: a ray that met nothing stops at the cone's full
    range, the longest of the episode, so shorter rays without echo are the lost ones.
    """
    rays = [r.rays for r in s.records]
    if all(r is None for r in rays):
        return
    lengths = np.array([0 if r is None else len(r.echo) for r in rays])
    present = [r for r in rays if r is not None]
    origins = np.concatenate([r.origins for r in present]).reshape(-1, 3)
    ends = np.concatenate([r.ends for r in present]).reshape(-1, 3)
    echo = np.concatenate([np.asarray(r.echo, bool) for r in present])
    reach = np.linalg.norm(ends - origins, axis=1)
    lost = ~echo & (reach < reach.max(initial=0.0) * (1 - 1e-6))
    colors = np.where(echo, _rgba(ECHO_RAY_COLOR), np.where(lost, _rgba(LOST_RAY_COLOR), _rgba(MISS_RAY_COLOR)))
    rec.send_columns("world/robot/sonar/rays", indexes=s.index(), strict=True,
                     columns=[strips_column(np.stack([origins, ends], axis=1), lengths),
                              *rr.LineStrips3D.columns(colors=colors.astype(np.uint32)).partition(lengths)])
    step_of_ray = np.repeat(np.arange(len(lengths)), lengths)
    lost_per_step = np.bincount(step_of_ray[lost], minlength=len(lengths))
    rec.send_columns("world/robot/sonar/lost", indexes=s.index(), strict=True,
                     columns=rr.Points3D.columns(positions=ends[lost]).partition(lost_per_step))
    rec.log("world/robot/sonar/lost", rr.Points3D.from_fields(colors=[LOST_POINT_COLOR], radii=[0.03]),
            static=True)


def _rgba(c) -> int:
    return (c[0] << 24) | (c[1] << 16) | (c[2] << 8) | c[3]


def send_net(rec: rr.RecordingStream, s: Steps) -> None:
    """net/inputs, net/context, net/outputs as bar charts (Fig. 3), where the records have them."""
    for name in ("inputs", "context", "outputs"):
        rows = np.array([getattr(r, name) is not None for r in s.records])
        if not rows.any():
            continue
        vals = [np.asarray(getattr(r, name), float).ravel() for r in s.records if getattr(r, name) is not None]
        if len({len(v) for v in vals}) != 1:
            raise ValueError(f"StepRecord.{name}: length changes within the episode")
        rec.send_columns(f"net/{name}", indexes=s.index(np.flatnonzero(rows)), strict=True,
                         columns=[tensor_rows(np.array(vals))])


_LEVELS = {"collision": "ERROR", "failure": "WARN", "goal": "INFO"}


def send_events(rec: rr.RecordingStream, s: Steps, outcome: str) -> None:
    """The steps' events and the episode's outcome as a text log."""
    rows = [i for i, r in enumerate(s.records) if r.event]
    texts = [f"step {s.step[i]}: {s.records[i].event}" for i in rows]
    levels = [_LEVELS.get(s.records[i].event, "INFO") for i in rows]
    last = len(s.step) - 1
    rows.append(last)
    texts.append(f"outcome: {outcome} after {len(s.step)} steps, "
                 f"final drift {math.hypot(*(s.true[last, :2] - s.odom[last, :2])):.3f} m")
    levels.append({"success": "INFO", "collision": "ERROR"}.get(outcome, "WARN"))
    rec.send_columns("events", indexes=s.index(np.array(rows)), strict=True,
                     columns=rr.TextLog.columns(text=texts, level=levels))


def send_paths(rec: rr.RecordingStream, s: Steps, start: tuple[float, float], path_z: float = 0.01) -> None:
    """Both trajectories as they grow: step k adds the segment from step k-1's position (the
    task's start for k = 0) to step k's, and the scene's blueprint shows every segment up to
    the time cursor (record/blueprint.py), so the path is drawn as far as the robot has come."""
    for entity, poses, color in ((TRUE_PATH, s.true, (30, 90, 200, 255)), (ODOM_PATH, s.odom, (255, 140, 0, 255))):
        xy = np.vstack([np.asarray(start, float)[None, :2], poses[:, :2]])
        pts = np.column_stack([xy, np.full(len(xy), path_z)])
        segments = np.stack([pts[:-1], pts[1:]], axis=1)  # (n, 2, 3)
        rec.send_columns(entity, indexes=s.index(), strict=True,
                         columns=[strips_column(segments, np.ones(len(segments), np.int64))])
        rec.log(entity, rr.LineStrips3D.from_fields(colors=[color], radii=[0.015]), static=True)
