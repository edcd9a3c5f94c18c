"""Reading a suite folder's suite.csv (core/world/suite.py writes it).

read_suite(dir) -> one SuiteTask per row, the world file resolved in the
folder. Every column is checked before anything runs: a field longer than
MAX_FIELD characters, a tier or family the suite does not have, a metric out
of its range (METRIC_RANGES: a shortest path of 0 m would divide by zero, a
difficulty above 1 would fall outside every difficulty bin), a file outside
the folder, a (world, task) listed twice. Any problem is a UserError naming
the file, the line and the column.
"""
from __future__ import annotations

import contextlib
import csv
import io
import math
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path, PurePosixPath

from bulletnav.core.world.metrics import METRIC_KEYS
from bulletnav.core.world.suite_families import TIERS
from bulletnav.errors import UserError
from bulletnav.fileio import read_input_bytes

REQUIRED = ("world", "task", "family", "tier", "file", "shortest_path_m", "difficulty")
MAX_FIELD = 1024  # [characters] of one field (a world name, a file name, a number)
MAX_TASK = 10_000  # task indices are below this (a world file holds far fewer)
# [lo, hi] of each metric column; shortest_path_m must be > 0 (lo is exclusive for it)
METRIC_RANGES = {"closest": (0.0, 1e4), "visibility": (0.0, 1e4), "dispersion": (0.0, 16.0),
                 "characteristic": (0.0, 1e4), "tortuosity": (1.0, 1e4), "shortest_path_m": (0.0, 1e4),
                 "difficulty": (0.0, 1.0)}
_POSITIVE = ("shortest_path_m",)


@dataclass(frozen=True)
class SuiteTask:
    world: str  # the world's name
    task: int  # its index in the world file
    family: str
    tier: int  # 1, 2, 3
    file: Path  # the world file
    metrics: dict[str, float]  # METRIC_KEYS present in the file
    shortest_path_m: float  # [m] the C-space shortest path, start to goal
    difficulty: float  # [-] in [0, 1]


class _Bad(Exception):
    """One field wrong: (column, message); read_suite adds the file and line."""


def read_suite(folder: Path) -> list[SuiteTask]:
    """The tasks of a suite folder, in file order."""
    path = folder / "suite.csv"
    if not folder.is_dir():
        raise UserError(f"--suite {folder}: no such folder")
    if not path.is_file():
        raise UserError(f"--suite {folder}: no suite.csv in it (bulletnav suite make writes one)")
    try:
        text = read_input_bytes(path).decode("utf-8")
    except (OSError, UnicodeDecodeError) as err:
        raise UserError(f"{path}: cannot read: {err}") from None
    rows = _rows(path, text)
    missing = [c for c in REQUIRED if rows and c not in rows[0][1]] or ([] if rows else ["(no rows)"])
    if missing:
        raise UserError(f"{path}: missing column {missing[0]}")
    tasks: list[SuiteTask] = []
    seen: dict[tuple[str, int], int] = {}
    for line, row in rows:
        try:
            task = _task(folder, row)
        except _Bad as err:
            column, message = err.args
            raise UserError(f"{path}: line {line}, column {column}: {message}") from None
        first = seen.setdefault((task.world, task.task), line)
        if first != line:
            raise UserError(f"{path}: line {line}: world {task.world!r} task {task.task} is listed "
                            f"twice (line {first} too)")
        tasks.append(task)
    return tasks


@contextlib.contextmanager
def _field_limit(limit: int) -> Iterator[None]:
    previous = csv.field_size_limit(limit)
    try:
        yield
    finally:
        csv.field_size_limit(previous)


def _rows(path: Path, text: str) -> list[tuple[int, dict[str, str]]]:
    """(line, row) of each data row; a field over MAX_FIELD, a short or long row is a UserError."""
    reader = csv.DictReader(io.StringIO(text), restkey="\0extra")
    rows = []
    with _field_limit(MAX_FIELD):
        try:
            for row in reader:
                line = reader.line_num
                if "\0extra" in row or None in row.values():
                    raise UserError(f"{path}: line {line}: expected {len(reader.fieldnames or ())} "
                                    "fields, as the header has")
                rows.append((line, row))
        except csv.Error as err:
            raise UserError(f"{path}: line {reader.line_num + 1}: not CSV ({err}; a field holds at most "
                            f"{MAX_FIELD} characters)") from None
    return rows


def _task(folder: Path, row: dict[str, str]) -> SuiteTask:
    family = row["family"]
    if family not in TIERS:
        raise _Bad("family", f"unknown family {family!r} (one of {', '.join(TIERS)})")
    tier = _whole(row, "tier", 1, len(TIERS[family]))
    return SuiteTask(world=_name(row, "world"), task=_whole(row, "task", 0, MAX_TASK - 1), family=family,
                     tier=tier, file=folder / _file(row["file"]),
                     metrics={k: _metric(row, k) for k in METRIC_KEYS if k in row},
                     shortest_path_m=_metric(row, "shortest_path_m"), difficulty=_metric(row, "difficulty"))


def _name(row: dict[str, str], key: str) -> str:
    if not row[key].strip():
        raise _Bad(key, "expected a name, got an empty field")
    return row[key]


def _file(name: str) -> str:
    """A world file in the suite folder: relative, no '..', ending .toml."""
    parts = PurePosixPath(name.replace("\\", "/")).parts
    if not name.endswith(".toml") or not parts or parts[0] == "/" or ".." in parts:
        raise _Bad("file", f"expected a .toml file name inside the suite folder, got {name!r}")
    return name


def _number(row: dict[str, str], key: str) -> float:
    try:
        x = float(row[key])
    except ValueError:
        raise _Bad(key, f"expected a number, got {row[key]!r}") from None
    if not math.isfinite(x):
        raise _Bad(key, f"expected a finite number, got {row[key]!r}")
    return x


def _whole(row: dict[str, str], key: str, lo: int, hi: int) -> int:
    x = _number(row, key)
    if x != int(x) or not lo <= x <= hi:
        raise _Bad(key, f"expected a whole number in [{lo}, {hi}], got {row[key]!r}")
    return int(x)


def _metric(row: dict[str, str], key: str) -> float:
    x, (lo, hi) = _number(row, key), METRIC_RANGES[key]
    if not (lo < x if key in _POSITIVE else lo <= x) or x > hi:
        low = f"> {lo:g}" if key in _POSITIVE else f">= {lo:g}"
        raise _Bad(key, f"expected a number {low} and <= {hi:g}, got {row[key]!r}")
    return x
