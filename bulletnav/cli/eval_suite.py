"""`bulletnav eval --suite DIR [NAV-OPTIONS] ...`: the graded suite, by tier and family.

cli/episodes.py runs every task listed in DIR/suite.csv as `eval` runs any
world (the same campaign, results journal, resume, workers, scheduler and
recordings); the JSON is eval's plus `tiers`, `families`, `suite` and `difficulty_bins`
(studies/suite.py), and `label` (navigator / robot and the setting) for `suite plot`.
"""
from __future__ import annotations

from pathlib import Path

from bulletnav.core.world.loader import load_world
from bulletnav.core.world.suite_csv import SuiteTask, read_suite
from bulletnav.errors import UserError
from bulletnav.resources import worlds_dir
from bulletnav.studies.paper import markdown_rows
from bulletnav.studies.suite import suite_markdown, suite_report


def suite_folder(text: str) -> Path:
    """A suite folder, or the name of a shipped one (`suite` -> worlds/suite)."""
    p = Path(text)
    shipped = worlds_dir() / text
    return shipped if not p.is_dir() and (shipped / "suite.csv").is_file() else p


def suite_worlds(tasks: list[SuiteTask]) -> list:
    """The suite's worlds in file order; every row's world and task must exist."""
    worlds = {}
    for t in tasks:
        if t.world not in worlds:
            worlds[t.world] = load_world(t.file)
            if worlds[t.world].name != t.world:
                raise UserError(f"{t.file}: named {worlds[t.world].name!r}, suite.csv says {t.world!r}")
        if t.task >= len(worlds[t.world].tasks):
            raise UserError(f"{t.file}: suite.csv lists task {t.task}; the world has {len(worlds[t.world].tasks)}")
    return list(worlds.values())


def load_suite(args) -> tuple[list[SuiteTask], list]:
    """--suite's tasks and worlds (WORLD... and --suite together are bad input)."""
    if args.suite is None:
        raise UserError("eval: give WORLD... or --suite DIR")
    if args.worlds:
        raise UserError(f"--suite {args.suite}: give WORLD... or --suite DIR, not both")
    tasks = read_suite(suite_folder(args.suite))
    return tasks, suite_worlds(tasks)


def suite_document(doc: dict, tasks: list[SuiteTask], opts) -> str:
    """Add the suite's keys to eval's JSON document; the human text."""
    net = f" {opts.variant}" if opts.variant else f" {Path(opts.model).name}" if opts.model else ""
    doc["label"] = f"{opts.navigator}{net} / {opts.robot} ({opts.dynamics}, {opts.sonar} sonar, {opts.pose} pose)"
    doc.update(suite_report(doc["episodes"], tasks))
    return markdown_rows([doc]) + "\n\n" + suite_markdown(doc)
