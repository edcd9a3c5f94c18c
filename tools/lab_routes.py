"""Count the lab runs that follow the route they take in simulation (paper section 6: 14 of 32).

    .venv/bin/python tools/lab_routes.py [--workers N] [--model FILE] [--seed S] [--sonar MODE] [--out FILE.json]

Prints a summary and one line per task; --out writes the JSON document.
Used by no shipped command (it lived in bulletnav/studies/ until issue 26).

"Out of the successful runs, in only 14 cases the trajectories were similar
in both simulation and experiment. In the remaining 18 cases either the gaps
were not sensed well enough or the apparent increase in widths of the
objects encouraged the robot to take a [different route]." Here every task
of the 7 lab worlds runs twice with the shipped tricycle net: as the lab
(studies/paper.EXPERIMENT: PyBullet, slip, odometry, the realistic sonar)
and as the simulation (studies/paper.SIMULATION: kinematic tricycle, ideal
sonar, true pose). Two successful runs take the same route when they pass
every object on the same side: the loop made of one true path and the other
one reversed (closed between their ends) encloses no object's centre (even-
odd rule). The Hausdorff distance between the paths is given beside it.
"""
from __future__ import annotations

import argparse
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from bulletnav.core.world.model import World  # noqa: E402
from bulletnav.fileio import atomic_write_text, dumps_json  # noqa: E402
from bulletnav.runner import journal  # noqa: E402
from bulletnav.runner.campaign import run_campaign  # noqa: E402
from bulletnav.runner.jobs import Job, jobs_for, run_traced  # noqa: E402
from bulletnav.studies.paper import EXPERIMENT, SIMULATION, shipped_worlds  # noqa: E402

ROUTE_FIELDS = {"path": journal.POINTS}  # what route_job's rows hold beyond a run's JSON


def route_job(job: Job) -> dict:
    """One episode's run JSON and its true path [[x, y], ...] [m] (a campaign job function)."""
    traced = run_traced(job)
    if isinstance(traced, dict):
        return traced
    result, path = traced
    return {**result.run, "path": [[round(x, 4), round(y, 4)] for x, y in path]}


def _inside(loop: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Even-odd rule: which points (K, 2) lie inside the closed polygon loop (M, 2)."""
    a, b = loop, np.roll(loop, -1, axis=0)
    px, py = points[:, None, 0], points[:, None, 1]
    crosses = (a[None, :, 1] > py) != (b[None, :, 1] > py)
    with np.errstate(divide="ignore", invalid="ignore"):
        x_at = a[None, :, 0] + (py - a[None, :, 1]) * (b[None, :, 0] - a[None, :, 0]) / (b[None, :, 1] - a[None, :, 1])
    out: np.ndarray = np.sum(crosses & (px < x_at), axis=1) % 2 == 1
    return out


def same_route(world: World, path_a, path_b) -> bool:
    """Both paths pass every object of the world on the same side (module docstring)."""
    loop = np.vstack([np.asarray(path_a, float), np.asarray(path_b, float)[::-1]])
    centres = np.array([b.center for b in world.boxes] + [c.center for c in world.cylinders], float)
    return not len(centres) or not bool(_inside(loop, centres).any())


def hausdorff(path_a, path_b) -> float:
    """Symmetric Hausdorff distance [m] between two paths' points."""
    a, b = np.asarray(path_a, float), np.asarray(path_b, float)
    d = np.linalg.norm(a[:, None, :] - b[None, :, :], axis=-1)
    return float(max(d.min(axis=1).max(), d.min(axis=0).max()))


def compare_routes(worlds: list[World] | None = None, model: str = "", seed: int = 0,
                   workers: int | None = None, progress: bool = False, sonar: str = "realistic") -> dict:
    """The lab (hearing `sonar`) and simulation runs of every task side by side; how many
    successful pairs match."""
    worlds = list(worlds) if worlds is not None else shipped_worlds("lab")
    options = [replace(o, model=model, seed=seed).resolved() for o in (replace(EXPERIMENT, sonar=sonar), SIMULATION)]
    lab_jobs, sim_jobs = (jobs_for(worlds, o) for o in options)
    runs = run_campaign(lab_jobs + sim_jobs, workers, None, progress, "routes", fn=route_job, fields=ROUTE_FIELDS)
    lab_runs, sim_runs = runs[:len(lab_jobs)], runs[len(lab_jobs):]
    by_name = {w.name: w for w in worlds}
    pairs = []
    for a, b in zip(lab_runs, sim_runs, strict=True):
        both = a.get("outcome") == "success" and b.get("outcome") == "success"
        pairs.append({"world": a["world"], "task": a["task"], "lab": a.get("outcome"), "simulation": b.get("outcome"),
                      "same_route": bool(both and same_route(by_name[a["world"]], a["path"], b["path"])),
                      "hausdorff_m": hausdorff(a["path"], b["path"]) if "path" in a and "path" in b else None})
    ok = [p for p in pairs if p["lab"] == "success" and p["simulation"] == "success"]
    return {"runs": len(pairs), "lab_successes": sum(p["lab"] == "success" for p in pairs),
            "both_successful": len(ok), "same_route": sum(p["same_route"] for p in ok),
            "paper": {"lab_successes": 32, "same_route": 14}, "pairs": pairs,
            "options": {"lab": options[0].as_dict(), "simulation": options[1].as_dict()}}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=None)
    ap.add_argument("--model", default="")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", default="")
    ap.add_argument("--sonar", default="realistic", help="the lab's sonar (realistic, rules, webots, ideal)")
    args = ap.parse_args()
    doc = compare_routes(model=args.model, seed=args.seed, workers=args.workers, progress=False, sonar=args.sonar)
    for p in doc["pairs"]:
        h = "-" if p["hausdorff_m"] is None else f"{p['hausdorff_m']:.2f}"
        print(f"{p['world']:18s} task {p['task']}: lab {p['lab']:9s} simulation {p['simulation']:9s} "
              f"same route {'yes' if p['same_route'] else 'no ':3s} Hausdorff {h} m")
    print(f"lab successes {doc['lab_successes']} of {doc['runs']}; both successful {doc['both_successful']}; "
          f"same route as in simulation {doc['same_route']} (paper: 14 of its 32 lab successes)")
    if args.out:
        atomic_write_text(args.out, dumps_json(doc))


if __name__ == "__main__":
    main()
