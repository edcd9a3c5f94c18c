"""`bulletnav suite prune DIR --results FILE [--json]`: drop the tasks the oracle could not do.

FILE holds the oracle's lab-setting runs on DIR's tasks: an `eval --suite DIR
--navigator oracle --json` document (its `episodes`) or a results journal
(`eval --results`). studies/suite_prune.py decides; here the files are read
and written: DIR/infeasible.csv first (the record), then DIR/suite.csv, then
the world files no task of suite.csv names are deleted, every step atomic and
a second prune with the same FILE a no-op. --json: {"dir", "removed", "kept",
"tasks": [removed rows]}.
"""
from __future__ import annotations

import json
from pathlib import Path

from bulletnav.cli.common import add_json, atomic_write_text, emit_json, say, writable_path
from bulletnav.core.world.suite_csv import read_suite
from bulletnav.errors import UserError
from bulletnav.fileio import read_input_bytes
from bulletnav.runner.journal import HEADER, read_journal
from bulletnav.studies.suite_prune import INFEASIBLE_NAME, PruneRefused, prune_suite, removal_counts


def add_prune(ssub) -> None:
    prune = ssub.add_parser("prune", help="remove the tasks the oracle could not do (to infeasible.csv)")
    prune.add_argument("dir", metavar="DIR", help="a suite folder (with suite.csv)")
    prune.add_argument("--results", required=True, metavar="FILE",
                       help="the oracle's lab-setting runs on DIR: eval --suite --navigator oracle --json "
                            "output, or its --results journal (.jsonl)")
    add_json(prune)
    prune.set_defaults(func=prune_command)


def prune_command(args) -> int:
    folder, results = Path(args.dir), Path(args.results)
    read_suite(folder)  # a damaged suite.csv: one line naming file, line and column
    for name in ("suite.csv", INFEASIBLE_NAME):  # rewritten in place: regular files, a folder they fit in
        writable_path(folder / name, "DIR")
    runs = oracle_runs(results)
    try:
        pruned = prune_suite(_text(folder / "suite.csv"), _text(folder / INFEASIBLE_NAME, missing_ok=True), runs)
    except PruneRefused as err:
        raise UserError(f"--results {results}: {err}") from None
    atomic_write_text(folder / INFEASIBLE_NAME, pruned.infeasible_csv)
    atomic_write_text(folder / "suite.csv", pruned.suite_csv)
    for name in pruned.dropped_files:
        world = folder / name
        if world.parent.resolve() == folder.resolve() and world.suffix == ".toml" and world.is_file():
            world.unlink()
    n_removed, total = len(pruned.removed), len(pruned.removed) + pruned.kept
    why = f" ({removal_counts(pruned.removed)})" if n_removed else ""
    listed = pruned.infeasible_csv.count("\n") - 1
    say(f"removed {n_removed} of {total} tasks as infeasible for the oracle{why}; "
        f"{pruned.kept} remain; {folder / INFEASIBLE_NAME} lists {listed}", bool(args.json))
    if args.json:
        emit_json({"dir": str(folder), "removed": n_removed, "kept": pruned.kept,
                   "tasks": [_typed(r) for r in pruned.removed]})
    return 0


def oracle_runs(path: Path) -> list[dict]:
    """The runs of a results journal or of an `eval --json` document's episodes."""
    data = _bytes(path)
    first = data.split(b"\n", 1)[0]
    try:
        head = json.loads(first.decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError):
        head = None
    if isinstance(head, dict) and head.get("bulletnav") == HEADER["bulletnav"]:
        return list(read_journal(path).rows)
    try:
        doc = json.loads(data.decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError, RecursionError):
        raise UserError(f"--results {path}: neither a results journal nor an eval --json document") from None
    runs = doc.get("episodes") if isinstance(doc, dict) else None
    if not isinstance(runs, list) or not all(isinstance(r, dict) for r in runs):
        raise UserError(f"--results {path}: no `episodes` list (not an eval --json document)")
    return runs


def _typed(row: dict[str, str]) -> dict[str, object]:
    """A CSV row with its numbers as numbers (task and tier whole)."""
    words = ("world", "family", "file", "outcome")
    return {k: v if k in words else int(v) if k in ("task", "tier") else float(v) for k, v in row.items()}


def _bytes(path: Path) -> bytes:
    try:
        return read_input_bytes(path)
    except OSError as err:
        raise UserError(f"--results {path}: cannot read: {err.strerror or err}") from None


def _text(path: Path, missing_ok: bool = False) -> str:
    if missing_ok and not path.exists():
        return ""
    try:
        return read_input_bytes(path).decode("utf-8")
    except (OSError, UnicodeDecodeError) as err:
        raise UserError(f"{path}: cannot read: {err}") from None
