"""`bulletnav world metrics FILE... [--robot point|tricycle] [--json]` (core/world/metrics.py).

BARN's difficulty metrics of every task of every world, on the robot's C-space
(default the tricycle's). Human output: a table per world. --json:
{"robot", "radius", "records": [one record per (world, task)]}, each record
{"file", "world", "task", "feasible", "cell" (the C-space cell [m]: 0.04, coarser on an
arena over the cell budget), and every METRIC_KEYS value (null when the C-space holds no
path)}. FILE is a world file or a shipped world's name. The tables go to stdout (to
stderr under --json). A bad file, or an arena over core/budgets.py's metrics_cells or
metrics_pairs even at the coarsest cell: one line naming it, exit 2, nothing printed.
"""
from __future__ import annotations

from bulletnav.cli.common import emit_json, say
from bulletnav.core.world.cspace import robot_radius
from bulletnav.core.world.loader import load_world, world_path
from bulletnav.core.world.metrics import METRIC_KEYS, metrics_cell, world_metrics
from bulletnav.core.world.model import World

HEADER = ("task", "closest", "visib", "disp", "char", "tort", "path_m", "diff")


def metric_records(file: str, world: World, radius: float, cell: float | None = None) -> list[dict]:
    """One record per task of a world (cell [m]: default metrics_cell of its arena)."""
    cell = metrics_cell(world, file) if cell is None else cell
    out = []
    for i, m in enumerate(world_metrics(world, radius, cell)):
        values = m.record() if m is not None else dict.fromkeys(METRIC_KEYS)
        out.append({"file": file, "world": world.name, "task": i, "feasible": m is not None, "cell": cell,
                    **values})
    return out


def _table(records: list[dict]) -> str:
    first = records[0]
    lines = [f"{first['world']} ({first['file']}, C-space cells of {first['cell']:g} m)",
             "  " + " ".join(f"{h:>8}" for h in HEADER)]
    for r in records:
        cells = [f"{r[k]:8.3f}" if r["feasible"] else f"{'-':>8}" for k in METRIC_KEYS]
        lines.append("  " + f"{r['task']:>8} " + " ".join(cells) + ("" if r["feasible"] else "  no path"))
    return "\n".join(lines) + "\n"


def metrics_command(args) -> int:
    worlds = [(f, load_world(world_path(f))) for f in args.files]  # every file checked before any output
    cells = [metrics_cell(w, str(f)) for f, w in worlds]  # and every arena's cell budget
    radius = robot_radius(args.robot)
    records = []
    for (file, world), cell in zip(worlds, cells, strict=True):
        recs = metric_records(str(file), world, radius, cell)
        if recs:
            say(_table(recs), getattr(args, "json", False))
        records += recs
    if getattr(args, "json", False):
        emit_json({"robot": args.robot, "radius": round(radius, 4), "records": records})
    return 0
