"""`bulletnav suite make|show|plot`: the graded benchmark (core/world/suite.py).

make: --seed N --out DIR writes DIR/<world>.toml and DIR/suite.csv (one row per
(world, task): world, task, family, tier, file, the BARN metrics, shortest_path_m,
difficulty); the same seed gives the same bytes. --json: {"out", "seed",
"worlds", "tasks", "tiers": {"1": {"tasks", "difficulty"}, ...}}.
show: DIR --out FILE draws one world per family x tier.
plot: RESULTS.json... --out FILE draws success against difficulty, one curve
per `eval --suite --json` document (labelled by its navigator).
prune: DIR --results FILE removes the tasks the oracle's runs did not succeed on
(to DIR/infeasible.csv; cli/suite_prune.py).
"""
from __future__ import annotations

import argparse
from pathlib import Path

from bulletnav.cli.common import (
    add_actions,
    add_json,
    add_seed,
    atomic_write_bytes,
    atomic_write_text,
    emit_json,
    plot_path,
    positive_int,
    say,
)
from bulletnav.cli.outputs import output_dir, planned_dir
from bulletnav.cli.suite_prune import add_prune
from bulletnav.core.world.loader import dump_world
from bulletnav.core.world.suite import make_suite, suite_csv, tier_means
from bulletnav.core.world.suite_families import FAMILIES


def register(sub) -> None:
    ssub = add_actions(sub, "suite", "the graded benchmark: make, show, plot, prune", "make, show, plot or prune")
    make = ssub.add_parser("make", help="write the graded suite: 9 families x 3 tiers of worlds")
    add_seed(make)
    make.add_argument("--out", required=True, metavar="DIR", help="folder to write the worlds and suite.csv into")
    make.add_argument("--worlds", type=positive_int, default=2, metavar="K", help="worlds per family and tier (2)")
    make.add_argument("--tasks", type=positive_int, default=3, metavar="T", help="tasks per world (3)")
    make.add_argument("--families", type=_families, default=tuple(FAMILIES), metavar="NAME,...",
                      help="only these families (default all: " + ", ".join(FAMILIES) + ")")
    add_json(make)
    make.set_defaults(func=make_command)
    show = ssub.add_parser("show", help="draw one world per family and tier")
    show.add_argument("dir", metavar="DIR", help="a suite folder (with suite.csv)")
    show.add_argument("--out", required=True, metavar="FILE", help="picture to write (.png, .svg, .pdf)")
    add_json(show)
    show.set_defaults(func=show_command)
    plot = ssub.add_parser("plot", help="success against difficulty from `eval --suite --json` results")
    plot.add_argument("results", nargs="+", metavar="RESULTS", help="JSON files written by eval --suite --json")
    plot.add_argument("--out", required=True, metavar="FILE", help="picture to write (.png, .svg, .pdf)")
    add_json(plot)
    plot.set_defaults(func=plot_command)
    add_prune(ssub)


def _families(text: str) -> tuple[str, ...]:
    names = tuple(n.strip() for n in text.split(",") if n.strip())
    bad = [n for n in names if n not in FAMILIES]
    if bad or not names:
        raise argparse.ArgumentTypeError(f"unknown family {bad[0] if bad else text!r} "
                                         f"(families: {', '.join(FAMILIES)})")
    return names


def make_command(args) -> int:
    planned_dir(args.out, "--out", files=("suite.csv",))  # before the suite is made
    entries = make_suite(args.seed, worlds=args.worlds, tasks=args.tasks, families=args.families)
    texts = {f"{e.world.name}.toml": dump_world(e.world) for e in entries}
    csv = suite_csv(entries, {e.world.name: f"{e.world.name}.toml" for e in entries})
    out = output_dir(args.out, "--out")
    for name, text in texts.items():
        atomic_write_text(out / name, text)
    atomic_write_text(out / "suite.csv", csv)
    means = tier_means(entries)
    n_tasks = sum(len(e.metrics) for e in entries)
    say(f"wrote {out}: {len(entries)} worlds, {n_tasks} tasks; mean difficulty by tier "
        + ", ".join(f"{t}: {m:.3f}" for t, m in means.items()), bool(args.json))
    if args.json:
        emit_json({"out": str(out), "seed": args.seed, "worlds": len(entries), "tasks": n_tasks,
                   "tiers": {str(t): {"tasks": sum(len(e.metrics) for e in entries if e.tier == t),
                                      "difficulty": round(m, 4)} for t, m in means.items()}})
    return 0


def show_command(args) -> int:
    from bulletnav.cli.suite_read import first_worlds
    out, fmt = plot_path(args.out, "--out")
    picked = first_worlds(Path(args.dir))
    from bulletnav.plots.suite import render_suite
    atomic_write_bytes(out, render_suite(picked, fmt=fmt))
    say(f"wrote {out}: {len(picked)} worlds", bool(args.json))
    if args.json:
        emit_json({"dir": str(args.dir), "out": str(out), "format": fmt, "worlds": [w.name for _, _, w, _ in picked]})
    return 0


def plot_command(args) -> int:
    from bulletnav.cli.suite_read import success_curves
    out, fmt = plot_path(args.out, "--out")
    curves = success_curves([Path(p) for p in args.results])
    from bulletnav.plots.suite import render_success
    atomic_write_bytes(out, render_success(curves, fmt=fmt))
    say(f"wrote {out}: {len(curves)} curves", bool(args.json))
    if args.json:
        emit_json({"out": str(out), "format": fmt, "curves": [
            {"label": c[0], "difficulty": list(c[1]), "success": list(c[2]), "runs": list(c[3])} for c in curves]})
    return 0
