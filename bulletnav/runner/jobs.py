"""A campaign's jobs and what a worker does with one (campaign.py runs them).

Every job carries its world, task and options (seed included); its random
streams come from episode_seed(seed, world, task), so a job gives the same run
JSON in any process, in any order. A job that raises comes back as an error
row (world, task, seed, message), so the campaign goes on.
"""
from __future__ import annotations

import hashlib
import json
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path

from bulletnav.core.world.model import World
from bulletnav.navigators.registry import source_file
from bulletnav.runner.episode import EpisodeResult, file_digest, model_digest, run_episode
from bulletnav.runner.options import EpisodeOptions


@dataclass(frozen=True)
class Job:
    world: World
    task: int
    options: EpisodeOptions
    record: str = ""  # .rrd file for this episode's recording, "" = none

    @property
    def key(self) -> str:
        """Identity in a results file: world (name and content), task, every option
        (seed included) and the weights' digest, so an edited world file, another
        option or retrained weights are run afresh."""
        opts = json.dumps(self.options.as_dict(), sort_keys=True)
        content = repr(replace(self.world, source=""))
        if self.world.meshes:  # out of World's repr (worlds without them keep their keys)
            content += f"|meshes={self.world.meshes!r}"
        weights = model_digest(self.options.resolved())
        robot = f"|{file_digest(self.options.urdf)}" if self.options.urdf else ""  # an edited URDF runs afresh
        source = source_file(self.options.navigator)  # a navigator from outside: its file, edited or not
        robot += f"|nav={file_digest(source)}" if source else ""
        digest = hashlib.sha1(f"{opts}|{content}|{weights}{robot}".encode()).hexdigest()[:16]
        return f"{self.world.name}/{self.task}/{digest}"


def jobs_for(worlds: Sequence[World], options: EpisodeOptions, record_dir: str | Path | None = None,
             ) -> list[Job]:
    """Every task of every world, in order."""
    out = []
    for world in worlds:
        for i in range(len(world.tasks)):
            rec = str(Path(record_dir) / f"{world.name}-task{i:02d}.rrd") if record_dir else ""
            out.append(Job(world, i, options, rec))
    return out


def error_row(job: Job, message: str) -> dict:
    return {"world": job.world.name, "task": job.task, "seed": job.options.seed,
            "outcome": "error", "error": " ".join(message.split())}


def run_job(job: Job) -> dict:
    """Run one job; an exception becomes an error row (the campaign goes on)."""
    try:
        if not job.record:
            return run_episode(job.world, job.task, job.options).run
        result = run_episode(job.world, job.task, job.options, recorder=_recorder(job))
        # the campaign overview recording draws every path (see write_overview)
        return {**result.run, "trajectory": [[s.true_pose.x, s.true_pose.y] for s in result.steps]}
    except Exception as err:  # a run that raises is recorded, not fatal
        return error_row(job, f"{type(err).__name__}: {err}")


def run_traced(job: Job) -> tuple[EpisodeResult, list[tuple[float, float]]] | dict:
    """One episode and its true path from the start [(x, y), ...] [m], or the error row
    (for job functions that add their own measures of the path: studies)."""
    try:
        result = run_episode(job.world, job.task, job.options)
    except Exception as err:  # a run that raises is an error row, as in run_job
        return error_row(job, f"{type(err).__name__}: {err}")
    start = job.world.tasks[job.task].start
    return result, [(start[0], start[1])] + [(s.true_pose.x, s.true_pose.y) for s in result.steps]


def _recorder(job: Job):
    from bulletnav.record.episode import EpisodeRecorder
    opts = job.options.resolved()
    return EpisodeRecorder(job.record, job.world, opts.robot, job.task, opts.seed, urdf=opts.urdf or None)
