"""What recording costs: per step and per episode, and on the 38-run lab.

    .venv/bin/python bench/bench_record.py            # recorder alone, synthetic-free real motions
    .venv/bin/python bench/bench_record.py --lab      # also `bulletnav lab` with and without --record-dir

Part 1 drives the KinematicTricycle (tests/record/record_drive.py: real
kinematics, analytic sonar ranges and 120 rays per step) and times
EpisodeRecorder.record_step + close() against the motion itself.
Part 2 runs the lab campaign twice in-process (same seed, one worker) and
compares wall times: the target is <= 20 % extra for recording.
"""
from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "record"))

from record_drive import drive, lab_world  # noqa: E402

from bulletnav.core.world import Task, World  # noqa: E402
from bulletnav.record import EpisodeRecorder  # noqa: E402


def open_world() -> World:
    """The lab world's tasks in an arena with nothing in the way, so runs last as long as asked."""
    w = lab_world()
    return World(name="rec-open", arena=(40.0, 6.0), walls=True,
                 tasks=(Task((0.8, 3.0, 0.0), (39.0, 3.0)),) + w.tasks)


def time_recorder(n_steps: int, repeats: int, out: Path) -> tuple[float, float, int]:
    """Best-of wall time [s] of driving and of recording one episode of n_steps."""
    world = open_world()
    best_drive = best_rec = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        records = drive(world, 0, n_steps)
        t1 = time.perf_counter()
        rec = EpisodeRecorder(out / f"bench-{n_steps}.rrd", world, "tricycle", 0, 0)
        for r in records:
            rec.record_step(r)
        rec.close("success")
        t2 = time.perf_counter()
        best_drive, best_rec = min(best_drive, t1 - t0), min(best_rec, t2 - t1)
    return best_drive, best_rec, len(records)


def part_recorder(out: Path) -> None:
    EpisodeRecorder(out / "warm.rrd", lab_world(), "tricycle", 0, 0)  # imports, URDF parse
    print("steps  drive[s]  record[s]  record/step[ms]  size[kB]")
    for n in (50, 200, 800):
        d, r, steps = time_recorder(n, 3, out)
        size = (out / f"bench-{n}.rrd").stat().st_size / 1024
        print(f"{steps:5d}  {d:8.3f}  {r:9.3f}  {1000 * r / steps:15.3f}  {size:8.0f}")


def part_lab(out: Path) -> None:
    from bulletnav.cli import main

    def run(extra: list[str]) -> float:
        t0 = time.perf_counter()
        code = main(["lab", "--json", "--workers", "1", *extra])
        assert code in (0, 1), code
        return time.perf_counter() - t0

    # stdout carries the lab's JSON; keep it out of the table
    with open(os.devnull, "w") as sink:
        saved, sys.stdout = sys.stdout, sink
        try:
            run([])  # warm-up: imports, weights, URDF parse
            plain = run([])
            recorded = run(["--record-dir", str(out / "lab")])
        finally:
            sys.stdout = saved
    files = sorted((out / "lab").glob("*.rrd"))
    print(f"lab without recording: {plain:.2f} s; with --record-dir: {recorded:.2f} s "
          f"({100 * (recorded / plain - 1):+.1f} %), {len(files)} recordings, "
          f"{sum(f.stat().st_size for f in files) / 2**20:.1f} MB")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--lab", action="store_true", help="also time `bulletnav lab` with and without recording")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp)
        part_recorder(out)
        if args.lab:
            (out / "lab").mkdir()
            part_lab(out)


if __name__ == "__main__":
    main()
