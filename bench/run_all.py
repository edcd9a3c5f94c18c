"""Every benchmark in bench/, one after another, summed up in one table.

    .venv/bin/python bench/run_all.py            # the figures for README (several minutes)
    .venv/bin/python bench/run_all.py --quick    # fewer repeats, same table (about a minute idle)
    .venv/bin/python bench/run_all.py --raw      # also each script's own output
    .venv/bin/python bench/run_all.py --json     # the table as one JSON document

Each bench/bench_*.py script belongs to its author and prints its own table;
none has a machine-readable output, so this runs each one in a subprocess
(OMP/MKL threads pinned to 1, as in the campaign workers) and reads the
figures off the lines it prints. A script that fails, or whose lines no longer
parse, gives a row saying so and the exit code 1; the others still run. The
header names the machine (CPU model, cores, load average): the figures are
only comparable on the same machine. CPU time per call is the fairer figure
on a shared machine; wall time is what a user waits for.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import re
import subprocess
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

BENCH = Path(__file__).resolve().parent
ROOT = BENCH.parent
NUM = r"([-+]?\d+(?:\.\d+)?)"


@dataclass(frozen=True)
class Row:
    group: str  # what is measured
    what: str  # which variant
    value: str  # the figure with its unit
    target: str = ""  # the target, if any
    source: str = ""  # bench script


# ---- readers of each script's printed table ------------------------------------------

def sonar_rows(text: str) -> list[Row]:
    """bench_sonar.py: `name rays wall_ms cpu_ms` lines."""
    wanted = {"realistic scan, analytic (no rays)": "<= 2 ms", "realistic scan, PyBullet rayTestBatch": "<= 2 ms",
              "realistic multipath 0 scan, PyBullet rayTestBatch": "", "rules scan, analytic (no rays)": "<= 0.5 ms",
              "rules scan, PyBullet rayTestBatch": "", "webots scan, PyBullet rayTestBatch": "",
              "ideal scan, analytic (no rays)": "<= 0.2 ms", "ideal scan, PyBullet rayTestBatch": "",
              "oracle sector_min_ranges": ""}
    rows = []
    for line in text.splitlines():
        m = re.match(rf"^(.+?)\s+(\d+)\s+{NUM}\s+{NUM}\s*$", line)
        if m and m.group(1).strip() in wanted:
            name = m.group(1).strip()
            unit = "sectors" if name.startswith("oracle") else "rays"
            rows.append(Row("scan cost", f"{name} ({m.group(2)} {unit})",
                            f"{m.group(4)} ms cpu, {m.group(3)} ms wall", wanted[name]))
    return rows


def robot_rows(text: str) -> list[Row]:
    """bench_robot.py: the default PyBullet setting and the kinematic line."""
    rows = []
    for line in text.splitlines():
        if "<- default" in line:
            f = line.split()
            rows.append(Row("control steps/s", f"tricycle in PyBullet (physics {f[0]} s, {f[1]} iterations)",
                            f"{f[2]} cpu, {f[3]} wall"))
        elif line.strip().startswith("kinematic"):
            f = line.split()
            rows.append(Row("control steps/s", "kinematic tricycle", f"{f[1]} cpu, {f[2]} wall"))
    return rows


def train_rows(text: str) -> list[Row]:
    """bench_train.py: 4000 RPROP iterations (lean and torch loops), forward passes, steps."""
    rows = []
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) != 3 or not re.match(rf"^{NUM} (s|us)$", cells[1]):
            continue
        value, unit = float(cells[1].split()[0]), cells[1].split()[1]
        if "RPROP iterations" in cells[0] or "torch.optim" in cells[0]:
            label = "lean loop" if "lean" in cells[0] else "stock torch.optim.Rprop loop"
            rows.append(Row("training s/iteration", f"RPROP 24-6-12, 280 patterns, {label}",
                            f"{value / 4000 * 1e3:.3f} ms ({value:.2f} s / 4000)",
                            "<= 0.5 ms" if "lean" in cells[0] else ""))
        elif cells[0].startswith("whole navigator step"):
            rows.append(Row("navigator step", cells[0][len("whole navigator step, "):],
                            f"{value:.1f} {unit}", cells[2].strip("()")))
        elif cells[0].startswith("forward pass"):
            rows.append(Row("net forward pass", cells[0][len("forward pass "):], f"{value:.1f} {unit}",
                            cells[2]))
    return rows


def campaign_rows(text: str) -> list[Row]:
    """bench_campaign.py: | campaign | workers | runs | wall s | runs/s | cpu s | target s | success % |"""
    rows = []
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 8 and cells[1].isdigit():
            rows.append(Row("campaign runs/s", f"{cells[0]}, {cells[1]} worker(s)",
                            f"{cells[4]} runs/s ({cells[3]} s wall, {cells[5]} s cpu serial)",
                            f"<= {cells[6]} s"))
    return rows


def record_rows(text: str) -> list[Row]:
    """bench_record.py --lab: the recorder's share of the 38 lab runs, measured inside them."""
    rows = []
    for line in text.splitlines():
        m = re.search(rf"(\d+) lab episodes .* (wall|cpu) time: .*recorder {NUM} s = (\d+) ms/episode, "
                      rf"{NUM} ms/step: \+{NUM} %", line)
        if m:
            rows.append(Row("recording overhead", f"{m.group(1)} lab episodes, {m.group(2)} time",
                            f"+{m.group(6)} % ({m.group(5)} ms/step, {m.group(4)} ms/episode)", "<= 20 %"))
    return rows


def data_rows(text: str) -> list[Row]:
    """bench_data.py: the total line of the three paper-size datasets."""
    m = re.search(rf"^total\s+{NUM}\s+{NUM}\s+\(target < 30 s, sensor (\w+)\)", text, re.M)
    return [Row("datasets", f"the paper's three (140/30/47 + mirrors), {m.group(3)} sonar",
                f"{m.group(1)} s cpu, {m.group(2)} s wall", "< 30 s")] if m else []


def gym_rows(text: str) -> list[Row]:
    """bench_gym_resets.py: | env | num_envs x steps | first reset cpu s | env-steps/s | episodes ended |"""
    rows = []
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 5 and cells[0] in ("vector_entry_point", "sync"):
            rows.append(Row("Gym env-steps/s", f"random worlds, {cells[0]}, {cells[1]}", f"{cells[3]} cpu"))
    m = re.search(rf"ratio native / sync: {NUM}x", text)
    return rows + ([Row("Gym env-steps/s", "native (64 envs) / SyncVectorEnv (8 envs)", f"{m.group(1)}x",
                        ">= 20x")] if m else [])


@dataclass(frozen=True)
class Script:
    name: str
    full: tuple[str, ...]  # arguments for the README figures
    quick: tuple[str, ...]  # arguments for --quick
    read: Callable[[str], list[Row]]


SCRIPTS = [
    Script("bench_sonar.py", (), ("--scans", "100"), sonar_rows),
    Script("bench_robot.py", (), ("--steps", "200", "--rounds", "1"), robot_rows),
    Script("bench_train.py", (), (), train_rows),
    Script("bench_campaign.py", (), ("--navigator", "teacher"), campaign_rows),
    Script("bench_record.py", ("--lab", "--repeats", "0"), ("--lab", "--repeats", "0", "--navigator", "teacher"),
           record_rows),
    Script("bench_data.py", (), ("--sensor", "analytic"), data_rows),
    Script("bench_gym_resets.py", (), ("--quick",), gym_rows),
]


# ---- running them and the table ------------------------------------------------------

def machine() -> dict:
    """CPU model, cores and load: which machine the figures came from."""
    model = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {"cpu": model, "cores": os.cpu_count(), "python": platform.python_version(),
            "system": f"{platform.system()} {platform.release()}",
            "load_average": round(os.getloadavg()[0], 1)}


def run_script(script: Script, quick: bool) -> tuple[list[Row], str, float]:
    """Run one bench script; its rows (or one row saying why there are none), output, seconds."""
    env = {**os.environ, "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}
    argv = [sys.executable, str(BENCH / script.name), *(script.quick if quick else script.full)]
    t0 = time.perf_counter()
    proc = subprocess.run(argv, capture_output=True, text=True, cwd=ROOT, env=env)
    seconds = time.perf_counter() - t0
    if proc.returncode != 0:
        last = (proc.stderr.strip().splitlines() or ["no output"])[-1]
        return [Row("failed", script.name, f"exit {proc.returncode}: {last}", source=script.name)], \
            proc.stdout + proc.stderr, seconds
    rows = [Row(r.group, r.what, r.value, r.target, script.name) for r in script.read(proc.stdout)]
    return rows or [Row("failed", script.name, "printed nothing this reader knows (format changed?)",
                        source=script.name)], proc.stdout, seconds


def markdown(rows: list[Row], info: dict) -> str:
    head = (f"Machine: {info['cpu']}, {info['cores']} cores, {info['system']}, Python {info['python']}; "
            f"load average {info['load_average']} at start{' (--quick)' if info['quick'] else ''}.\n\n"
            "| benchmark | what | measured | target | script |\n| --- | --- | --- | --- | --- |\n")
    return head + "".join(f"| {r.group} | {r.what} | {r.value} | {r.target} | {r.source} |\n" for r in rows)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer repeats (the figures are rougher)")
    ap.add_argument("--raw", action="store_true", help="also print each script's own output (stderr)")
    ap.add_argument("--json", action="store_true", help="one JSON document instead of the table")
    ap.add_argument("--only", action="append", default=None, metavar="NAME",
                    help="run only bench scripts whose name contains NAME (may be repeated)")
    args = ap.parse_args(argv)
    info = {**machine(), "quick": args.quick}
    rows: list[Row] = []
    for script in SCRIPTS:
        if args.only and not any(o in script.name for o in args.only):
            continue
        print(f"running {script.name} ...", file=sys.stderr, flush=True)
        got, output, seconds = run_script(script, args.quick)
        print(f"  {seconds:.0f} s", file=sys.stderr, flush=True)
        if args.raw:
            print(output, file=sys.stderr, flush=True)
        rows += got
    info["load_average_end"] = round(os.getloadavg()[0], 1)
    if args.json:
        print(json.dumps({"machine": info, "rows": [r.__dict__ for r in rows]}, indent=2, sort_keys=True))
    else:
        print(markdown(rows, info) + f"\nload average {info['load_average_end']} at the end")
    return 1 if any(r.group == "failed" for r in rows) else 0


if __name__ == "__main__":
    sys.exit(main())
