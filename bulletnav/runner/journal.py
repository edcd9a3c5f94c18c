"""The results file of a campaign: a journal of JSON lines, a header line, then one row
per finished job, keyed by world, task and options. It is appended as jobs finish, so
a later campaign with the same file skips the jobs already done there (errors are
retried); at the end it is rewritten atomically: the rows of other jobs (other worlds,
other options) first, as they were, then the campaign's own in job order. One process
at a time holds it (journal_lock.py).

The header line identifies a journal: a file without it is refused, never
overwritten (a results file given by mistake, `--results victim.toml`). A
journal written before the header existed is still taken if every line of it
is a row (what bulletnav wrote then), and gains the header at the campaign's
final rewrite; an empty file is taken as an empty journal (nothing in it to
lose). A damaged row (not UTF-8, not JSON, a field missing or of the wrong
type) is a UserError naming the file and line; only a last line without its
newline, cut by a killed campaign, is dropped, and run again.

A journal is read line by line (issue 25): a line over MAX_LINE_BYTES or a file
over MAX_BYTES is refused before it is read whole, and a damaged line is refused
as soon as it is read, so a large garbage file costs a line's memory, not the file's.
"""
from __future__ import annotations

import contextlib
import json
import os
from collections.abc import Callable, Generator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Literal, TypeGuard, overload

from bulletnav.core import metrics
from bulletnav.core.params import MAX_SEED
from bulletnav.errors import UserError
from bulletnav.fileio import atomic_write_text, dumps_json

HEADER = {"bulletnav": "results journal", "version": 1}
HEADER_LINE = dumps_json(HEADER, indent=None)
MAX_BYTES = 256 << 20  # [bytes] a journal's rows are held in memory while a campaign runs
MAX_LINE_BYTES = 16 << 20  # [bytes] the longest row: a recorded path (~40 bytes a step) of 400 000 steps


def _number(v: object) -> TypeGuard[float]:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and abs(v) < 1e300  # no NaN/inf


# kinds of field (named as the message says them) and their checks
INT, STR, NUM, NUM_OR_NULL = "an integer >= 0", "a string", "a number >= 0", "a number or null"
SEED = f"an integer in [0, {MAX_SEED}]"  # as --seed takes (beyond 2**53: Python's json reads it exactly)
NUMBERS, POINTS, OBJECT = "a list of numbers", "a list of [x, y]", "an object"
KINDS: Mapping[str, Callable[[object], bool]] = {
    INT: lambda v: isinstance(v, int) and not isinstance(v, bool) and 0 <= v < 2 ** 53,
    SEED: lambda v: isinstance(v, int) and not isinstance(v, bool) and 0 <= v <= MAX_SEED,
    STR: lambda v: isinstance(v, str),
    NUM: lambda v: _number(v) and v >= 0,
    NUM_OR_NULL: lambda v: v is None or _number(v),
    NUMBERS: lambda v: isinstance(v, list) and all(_number(x) for x in v),
    POINTS: lambda v: isinstance(v, list) and all(KINDS[NUMBERS](p) and len(p) == 2 for p in v),
    OBJECT: lambda v: isinstance(v, dict),
}
RUN_FIELDS: Mapping[str, str] = {  # what episode.py's run JSON holds
    "world": STR, "task": INT, "seed": SEED, "outcome": STR, "steps": INT,
    "path_length": NUM, "path_ratio": NUM_OR_NULL, "undulations": INT,
    "undulations_per_1000": NUM_OR_NULL, "min_clearance": NUM_OR_NULL,
    "final_drift": NUM, "odometry_drift": NUM, "goal_error": NUM,
    "navigator": STR, "robot": STR, "options": OBJECT, "model_digest": STR,
}
ERROR_FIELDS: Mapping[str, str] = {"world": STR, "task": INT, "seed": SEED, "error": STR}
OPTIONAL_FIELDS: Mapping[str, str] = {"trajectory": POINTS}  # a recorded run's path [m]


@dataclass(frozen=True)
class Contents:
    rows: tuple[dict, ...]  # in file order, every one checked
    legacy: bool  # written before the header line existed


def load_results(path: str | Path | None, fields: Mapping[str, str] | None = None) -> dict[str, dict]:
    """Finished rows of an earlier (maybe interrupted) campaign, by key; errors left out.
    `fields`: what a finished row holds beyond RUN_FIELDS (a study's measures)."""
    return {key: row for key, row in load_rows(path, fields).items() if row["outcome"] != "error"}


def load_rows(path: str | Path | None, fields: Mapping[str, str] | None = None) -> dict[str, dict]:
    """Every row of a journal by key, errors and other campaigns' jobs included, in file
    order (a key written twice: its last row, at its first place)."""
    if not path or not Path(path).exists():
        return {}
    return {row["key"]: row for row in read_journal(path, fields).rows}


def read_journal(path: str | Path, fields: Mapping[str, str] | None = None) -> Contents:
    """The checked rows of an existing journal; UserError when it is not one or is damaged."""
    with contextlib.closing(_complete_lines(Path(path))) as lines:
        first = next(lines, None)
        if first is None:
            return Contents((), legacy=False)
        legacy = _header_problem(first) is not None
        if legacy and _row(first, 1, path, fields, quiet=True) is None:
            raise UserError(f"{path}: not a bulletnav results journal ({_header_problem(first)}); "
                            "refusing to overwrite it: give a new file")
        rows = [_row(first, 1, path, fields)] if legacy else []
        rows += [_row(line, n, path, fields) for n, line in enumerate(lines, start=2)]
    return Contents(tuple(rows), legacy)


def _complete_lines(path: Path) -> Generator[bytes, None, None]:
    """The file's lines that end in a newline, read one at a time (a last one without is cut:
    dropped); a file with no complete line but some bytes is no journal."""
    if not path.is_file():
        raise UserError(f"{path}: not a regular file")
    if path.stat().st_size > MAX_BYTES:
        raise UserError(f"{path}: larger than {MAX_BYTES >> 20} MiB, more than a results journal "
                        "holds; give a new file")
    with open(path, "rb") as file:
        for number, line in enumerate(iter(lambda: file.readline(MAX_LINE_BYTES + 1), b""), start=1):
            if len(line) > MAX_LINE_BYTES:
                raise UserError(f"{path}:{number}: a line longer than {MAX_LINE_BYTES >> 20} MiB; "
                                "not a results journal")
            if not line.endswith(b"\n"):
                if number == 1:
                    raise UserError(f"{path}: not a bulletnav results journal (no header line); "
                                    "refusing to overwrite it: give a new file")
                return
            yield line[:-1]


def _header_problem(line: bytes) -> str | None:
    try:
        head = json.loads(line.decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError):
        return "its first line is not the journal header"
    if not isinstance(head, dict) or head.get("bulletnav") != HEADER["bulletnav"]:
        return "its first line is not the journal header"
    if head.get("version") != HEADER["version"]:
        return f"journal version {head.get('version')!r}; this bulletnav reads version {HEADER['version']}"
    return None


@overload
def _row(line: bytes, number: int, path, fields, quiet: Literal[False] = False) -> dict: ...
@overload
def _row(line: bytes, number: int, path, fields, quiet: bool) -> dict | None: ...
def _row(line: bytes, number: int, path, fields, quiet: bool = False) -> dict | None:
    """The row on line `number`, checked; UserError naming the line (None when quiet)."""
    try:
        row = json.loads(line.decode("utf-8"))
        problem = row_problem(row, fields)
    except UnicodeDecodeError:
        problem = "not UTF-8 text"
    except (json.JSONDecodeError, RecursionError):
        problem = "not a JSON line"
    if problem is None:
        return row
    if quiet:
        return None
    raise UserError(f"{path}:{number}: damaged results row ({problem}); "
                    "remove that line to run its job again")


def row_problem(row, fields: Mapping[str, str] | None = None) -> str | None:
    """What is wrong with a results row, or None."""
    if not isinstance(row, dict):
        return "not a JSON object"
    if not isinstance(row.get("key"), str):
        return "no key"
    if row.get("outcome") not in (*metrics.OUTCOMES, "error"):
        return f"outcome {repr(row.get('outcome'))[:40]} is none of {', '.join(metrics.OUTCOMES)}, error"
    wanted = ERROR_FIELDS if row["outcome"] == "error" else {**RUN_FIELDS, **(fields or {})}
    for name, kind in {**wanted, **OPTIONAL_FIELDS}.items():
        if name not in row and name not in OPTIONAL_FIELDS:
            return f"field {name!r} missing"
        if name in row and not KINDS[kind](row[name]):
            return f"field {name!r} is not {kind}"
    if not row["key"].startswith(f"{row['world']}/{row['task']}/"):
        return "its key does not match its world and task"
    return None


class Journal:
    """Append-only results file while the campaign runs (flushed row by row); a new
    file starts with the header, a line cut by a killed campaign is dropped first."""

    def __init__(self, path: str | Path | None) -> None:
        self.file = _open(Path(path)) if path else None

    def append(self, row: dict) -> None:
        if self.file:
            self.file.write(dumps_json(row, indent=None) + "\n")
            self.file.flush()
            os.fsync(self.file.fileno())

    def close(self) -> None:
        if self.file:
            self.file.close()


def _open(path: Path):
    new = not path.exists() or path.stat().st_size == 0
    if not new:
        end = _end_of_last_line(path)
        if end != path.stat().st_size:
            os.truncate(path, end)
    # held open while the campaign runs; Journal.close() closes it
    file = open(path, "a", encoding="utf-8")  # noqa: SIM115
    if new:
        file.write(HEADER_LINE + "\n")
        file.flush()
    return file


def _end_of_last_line(path: Path, chunk: int = 1 << 16) -> int:
    """The offset just past the file's last newline (0: none), read from the end."""
    with open(path, "rb") as file:
        pos = file.seek(0, os.SEEK_END)
        while pos > 0:
            step = min(pos, chunk)
            pos -= step
            file.seek(pos)
            found = file.read(step).rfind(b"\n")
            if found >= 0:
                return pos + found + 1
    return 0


def discard_journal(path: str | Path) -> int:
    """Remove a results journal so that a campaign starts over (--fresh); the number of
    finished rows it held. A file that is not a journal is refused (UserError), never removed."""
    p = Path(path)
    if not (p.exists() or p.is_symlink()):
        return 0
    done = sum(row["outcome"] != "error" for row in read_journal(p).rows)
    p.unlink()
    return done


def rewrite(path: str | Path, rows: list[dict]) -> None:
    """Temporary file then rename: the results file is never half-written."""
    lines = [HEADER_LINE] + [dumps_json(r, indent=None) for r in rows]
    atomic_write_text(path, "".join(line + "\n" for line in lines))
