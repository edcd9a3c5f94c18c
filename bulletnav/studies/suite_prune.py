"""`suite prune`: the suite's tasks the oracle could not do, removed as infeasible.

Every task of the graded suite should be feasible, as checked by the oracle
(the privileged planner) in the lab setting: the generator checks a C-space
path; the oracle's own runs also meet slip, the footprint and its turning radius.
prune_suite() is pure: suite.csv's text, infeasible.csv's text ("" when none)
and the oracle's finished runs in; the new texts, the removed rows and the
world files no kept row names out. Kept rows keep their bytes and order;
infeasible.csv is suite.csv's columns plus `outcome`, earlier removals first
(one whose task is back in suite.csv is judged anew), so pruning twice with
the same runs changes nothing. A task with several runs is removed when any
of them did not succeed.
"""
from __future__ import annotations

import csv
from collections import Counter
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from bulletnav.core.metrics import OUTCOMES
from bulletnav.studies.paper import EXPERIMENT

INFEASIBLE_NAME = "infeasible.csv"  # beside suite.csv
ORACLE = "oracle"
# what the runs' options must say: the oracle, in the lab setting (the done-when's figures)
LAB_SETTING: Mapping[str, object] = {"navigator": ORACLE, "robot": EXPERIMENT.robot, "dynamics": EXPERIMENT.dynamics,
                                     "slip": EXPERIMENT.slip, "sonar": EXPERIMENT.sonar, "pose": EXPERIMENT.pose}


class PruneRefused(ValueError):
    """The runs cannot prune this suite (another navigator or setting, a task missing)."""


@dataclass(frozen=True)
class Pruned:
    suite_csv: str  # the new suite.csv
    infeasible_csv: str  # the new infeasible.csv (every removal so far)
    removed: tuple[dict[str, str], ...]  # rows removed now: suite.csv's columns + outcome
    kept: int  # tasks left in suite.csv
    dropped_files: tuple[str, ...]  # world files (suite.csv's `file`) no kept row names


def prune_suite(suite_text: str, infeasible_text: str, runs: Sequence[Mapping[str, Any]]) -> Pruned:
    """suite.csv without the tasks whose oracle runs did not all succeed."""
    header, rows = _rows(suite_text)
    outcome = _outcomes(runs)
    missing = [r for r in rows if (r["world"], r["task"]) not in outcome]
    if missing:
        raise PruneRefused(f"no finished oracle run of world {missing[0]['world']} task {missing[0]['task']} "
                           f"of suite.csv ({len(missing)} of {len(rows)} tasks have none)")
    kept = [r for r in rows if outcome[(r["world"], r["task"])] == "success"]
    removed = [{**r, "outcome": outcome[(r["world"], r["task"])]} for r in rows
               if outcome[(r["world"], r["task"])] != "success"]
    in_suite = {(r["world"], r["task"]) for r in rows}  # a task back in suite.csv is judged anew
    listed = [r for r in _earlier(infeasible_text, header) if (r["world"], r["task"]) not in in_suite] + removed
    names = {r["file"] for r in kept}
    dropped = tuple(dict.fromkeys(r["file"] for r in listed if r["file"] not in names))
    return Pruned(suite_csv=_text(header, kept), infeasible_csv=_text([*header, "outcome"], listed),
                  removed=tuple({k: v for k, v in r.items() if k} for r in removed), kept=len(kept),
                  dropped_files=dropped)


def removal_counts(removed: Sequence[Mapping[str, str]]) -> str:
    """'2 collisions, 3 failures' (outcomes in plural, by name)."""
    counts = Counter(r["outcome"] for r in removed)
    return ", ".join(f"{n} {k}{'' if n == 1 else 's'}" for k, n in sorted(counts.items())) or "none"


def _outcomes(runs: Sequence[Mapping[str, Any]]) -> dict[tuple[str, str], str]:
    """(world, task) -> 'success' or the first other outcome of its finished runs; the
    options checked (error rows are no finished run)."""
    out: dict[tuple[str, str], str] = {}
    for run in runs:
        if run.get("outcome") not in OUTCOMES:  # an error row: no finished run
            continue
        where = f"run {run.get('world')}/{run.get('task')}"
        options = run.get("options")
        if not isinstance(options, Mapping):
            raise PruneRefused(f"{where}: no options (not a bulletnav run)")
        for key, want in LAB_SETTING.items():
            if options.get(key) != want:
                why = "prune takes the oracle's runs" if key == "navigator" else "not the lab setting"
                raise PruneRefused(f"{where}: options.{key} is {options.get(key)!r}, not {want!r} ({why})")
        key2 = (str(run.get("world")), str(run.get("task")))
        if out.get(key2, "success") == "success":
            out[key2] = str(run.get("outcome"))
    return out


def _rows(text: str) -> tuple[list[str], list[dict[str, str]]]:
    """suite.csv's header and rows (each with its original line under '')."""
    lines = [line for line in text.split("\n") if line]
    if not lines:
        raise PruneRefused("suite.csv is empty")
    header = next(csv.reader([lines[0]]))
    rows = []
    for line in lines[1:]:
        row = dict(zip(header, next(csv.reader([line])), strict=False))
        rows.append({**row, "": line})
    return header, rows


def _earlier(text: str, header: list[str]) -> list[dict[str, str]]:
    """infeasible.csv's rows; its columns must be suite.csv's plus outcome."""
    if not text:
        return []
    head, rows = _rows(text)
    if head != [*header, "outcome"]:
        raise PruneRefused(f"{INFEASIBLE_NAME}: its columns are not suite.csv's plus outcome")
    return [{**r, "": r[""].rsplit(",", 1)[0]} for r in rows]


def _text(header: list[str], rows: Sequence[Mapping[str, str]]) -> str:
    """The CSV text: kept lines as they were, removed ones with their outcome appended."""
    lines = [",".join(header)] + [r[""] + (f",{r['outcome']}" if "outcome" in header else "") for r in rows]
    return "\n".join(lines) + "\n"
