"""One recording holding every episode of a campaign over its world, coloured by
outcome: the view of the paper's Figs. 5 and 8 (S = start, G = goal, T = where
a run that did not succeed ended).

Entity tree: campaign/<world>/{floor,walls,objects}, campaign/<world>/runs/task<i>
(the path), .../end (the T marker), campaign/<world>/tasks/task<i>/{start,goal};
"summary" is a markdown table of the outcomes. All static: a campaign has no time.
"""
from __future__ import annotations

import uuid
from collections import Counter
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt
import rerun as rr

from bulletnav.core.metrics import OUTCOMES
from bulletnav.core.world.model import World
from bulletnav.record.blueprint import campaign_blueprint
from bulletnav.record.io import check_rrd_path, write_atomically
from bulletnav.record.scene import GOAL_COLOR, START_COLOR, log_world

OUTCOME_COLORS = {"success": (30, 150, 60, 255), "collision": (220, 30, 30, 255),
                  "failure": (240, 150, 0, 255)}
ERROR_COLOR = (120, 120, 120, 255)  # a run that raised (campaign error rows)
_NAMESPACE = uuid.UUID("0c7e8a4e-6a43-4a36-9a0c-2f5b9d3e71c4")


@dataclass(frozen=True)
class CampaignEpisode:
    """What the overview needs of one run."""
    task: int
    outcome: str  # "success" | "collision" | "failure" (anything else is drawn grey)
    path: npt.NDArray[np.float64] | Sequence[Sequence[float]]  # (n, 2) [m] true positions, one per step

    def __post_init__(self) -> None:
        path = np.asarray(self.path, float).reshape(-1, 2)
        if not np.isfinite(path).all():
            raise ValueError(f"task {self.task}: path has non-finite positions")
        object.__setattr__(self, "path", path)


def _log_runs(rec: rr.RecordingStream, prefix: str, world: World,
              episodes: Sequence[CampaignEpisode]) -> None:
    for ep in episodes:
        if not 0 <= ep.task < len(world.tasks):
            raise ValueError(f"world {world.name!r} has no task {ep.task}")
        task = world.tasks[ep.task]
        color = OUTCOME_COLORS.get(ep.outcome, ERROR_COLOR)
        start = np.array([task.start[:2]])
        pts = np.vstack([start, ep.path]) if len(ep.path) else start
        strip = np.column_stack([pts, np.full(len(pts), 0.02)])
        label = f"task {ep.task}: {ep.outcome}"
        rec.log(f"{prefix}/runs/task{ep.task:02d}", rr.LineStrips3D(
            [strip], colors=[color], radii=[0.02], labels=[label], show_labels=False), static=True)
        if ep.outcome != "success":
            rec.log(f"{prefix}/runs/task{ep.task:02d}/end", rr.Points3D(
                [strip[-1]], colors=[color], radii=[0.06], labels=[f"T{ep.task}"]), static=True)


def _log_tasks(rec: rr.RecordingStream, prefix: str, world: World) -> None:
    for i, task in enumerate(world.tasks):
        rec.log(f"{prefix}/tasks/task{i:02d}", rr.Points3D(
            [(task.start[0], task.start[1], 0.03), (task.goal[0], task.goal[1], 0.03)],
            colors=[START_COLOR, GOAL_COLOR], radii=[0.05, 0.05], labels=[f"S{i}", f"G{i}"]),
            static=True)


def _summary(groups: Sequence[tuple[World, Sequence[CampaignEpisode]]]) -> str:
    lines = ["| world | runs | " + " | ".join(OUTCOMES) + " |", "|---" * (2 + len(OUTCOMES)) + "|"]
    total: Counter = Counter()
    for world, eps in groups:
        c = Counter(ep.outcome for ep in eps)
        total.update(c)
        lines.append(f"| {world.name} | {len(eps)} | " + " | ".join(str(c[o]) for o in OUTCOMES) + " |")
    n = sum(len(eps) for _, eps in groups)
    lines.append(f"| all | {n} | " + " | ".join(str(total[o]) for o in OUTCOMES) + " |")
    return "\n".join(lines)


def record_campaign(path: str | Path,
                    worlds_and_episodes: Iterable[tuple[World, Sequence[CampaignEpisode]]]) -> Path:
    """Write one .rrd with every episode's trajectory over its world (atomically)."""
    path = check_rrd_path(path)
    groups = [(world, list(eps)) for world, eps in worlds_and_episodes]
    names = [w.name for w, _ in groups]
    if len(set(names)) != len(names):
        raise ValueError(f"record_campaign: a world appears twice: {names}")
    entities = [(f"campaign/{w.name}", w) for w, _ in groups]
    rec_id = str(uuid.uuid5(_NAMESPACE, "|".join(f"{w.name}:{len(e)}" for w, e in groups)))

    def send(rec: rr.RecordingStream) -> None:
        for (prefix, world), (_, eps) in zip(entities, groups, strict=False):
            log_world(rec, world, prefix)
            _log_tasks(rec, prefix, world)
            _log_runs(rec, prefix, world, eps)
        rec.log("summary", rr.TextDocument(_summary(groups), media_type="text/markdown"), static=True)

    return write_atomically(path, rec_id, campaign_blueprint(entities), send)
