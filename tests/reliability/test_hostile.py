"""Hostile-input suite (issue 19): hypothesis mutates valid inputs of six kinds -- world
files, URDFs, results journals, .npz datasets, weights headers and numeric CLI options --
and feeds each to the command that reads it, in-process. Issue 25 adds two more: the
mesh files a URDF names (STL headers, floats, cuts, names) and the Gym API's arguments
(make keywords, reset tasks, actions: the single and the vector env refuse alike).

The property, for every example: the exit code is 0, 1 or 2; nothing escapes as an
exception and no traceback reaches stderr; exit 2 is exactly one line on stderr (but
`world check`, which lists every problem of a file, one a line); it ends
within HANG seconds (an interval timer stops it otherwise); and no file is left
half-written (no temporary file, and an output either absent or whole, per kind).

Bounded for CI: EXAMPLES per kind, derandomized (the same examples every run, no
example database written). Failures are collected, not shrunk: the first one fails the
test with its command line.
"""
import json
import os
import re
import signal
import stat
import struct
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from reliability_helpers import POINT_TEACHER, WORLD, cli

from bulletnav.resources import models_dir, urdf_path
from bulletnav.runner import journal_lock
from bulletnav.runner.journal import HEADER_LINE, read_journal

# [s] the property's bound: what it catches is work of hours (a huge --epochs); examples
# are in-process and each takes well under a second quiet, a few at load average 14 on
# 2 cores (issue 24: 30 s was no margin beside a `nice`d run under that load)
HANG = 120.0
OPEN_HANG = 30.0  # [s] for an example that a Bounds item rejects before any work (ms)
EXAMPLES = 50
SETTINGS = settings(max_examples=EXAMPLES, deadline=None, derandomize=True, database=None,
                    suppress_health_check=list(HealthCheck))

# Failures that items 1-14 of issue 19 fix on the other branch (rel): kind -> [(item, test)]
class _Hang(BaseException):
    """Raised by the interval timer: not an Exception, so nothing in the CLI catches it."""


@dataclass(frozen=True)
class Outcome:
    argv: tuple
    code: object
    err: str
    seconds: float
    crash: str = ""  # the exception that escaped cli(), "" if none
    timed_out: bool = False
    open_hang: bool = False  # timed out under OPEN_HANG (an example a Bounds item rejects)
    leftover: str = ""  # what is half-written, "" if nothing

    @property
    def lines(self) -> int:
        return len([line for line in self.err.splitlines() if line.strip()])

    @property
    def problem(self) -> str:
        """Why the property fails, "" when it holds."""
        if self.timed_out:
            return f"still running after {self.seconds:.0f} s"
        if self.crash or "Traceback" in self.err:
            return f"traceback: {self.crash or self.err[-300:]}"
        if self.code not in (0, 1, 2):
            return f"exit {self.code!r}"
        if self.code == 2 and self.lines != 1 and self.argv[:2] != ("world", "check"):
            return f"exit 2 with {self.lines} lines on stderr: {self.err[-300:]!r}"
        return self.leftover and f"half-written: {self.leftover}"


def attempt(argv, capfd, limit: float = HANG) -> Outcome:
    """`bulletnav argv` in-process under an interval timer of `limit` seconds."""
    def stop(signum, frame):
        raise _Hang()
    argv = tuple(str(a) for a in argv)
    previous = signal.signal(signal.SIGALRM, stop)
    start, crash, timed_out, code = time.monotonic(), "", False, None
    signal.setitimer(signal.ITIMER_REAL, limit)
    try:
        code = cli(argv)
    except _Hang:
        timed_out = True
    except Exception as err:  # the property forbids it; reported, not raised
        crash = " ".join(f"{type(err).__name__}: {err}".split())[:300]
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
    _, err = capfd.readouterr()
    return Outcome(argv, code, err, time.monotonic() - start, crash, timed_out,
                   timed_out and limit < HANG)


def verdict(kind: str, outcomes: list[Outcome]) -> None:
    """Fail on the first example that breaks the property."""
    for o in outcomes:
        if o.problem:
            pytest.fail(f"{kind}: {o.problem}\n  argv: {' '.join(o.argv)}")


def temp_files(folder: Path) -> list[str]:
    """Temporary files of an atomic write (fileio.py) that stayed behind."""
    return [p.name for p in folder.iterdir() if ".tmp" in p.name]


def _replace_number(text: str, index: int, literal: str) -> str:
    numbers = list(re.finditer(r"-?\d+(?:\.\d+)?(?:e-?\d+)?", text))
    if not numbers:
        return text
    m = numbers[index % len(numbers)]
    return text[:m.start()] + literal + text[m.end():]


HOSTILE_NUMBERS = ["0", "-1", "-0.0", "1e-300", "1e308", "-1e308", "nan", "inf", "-inf", "1e-9",
                   "123456789012345678901234567890", "0.5", "3", "1e6", "-1e6"]
TEXT_MUTATIONS = ("number", "number", "number", "drop_line", "dup_line", "bytes", "cut")


@st.composite
def mutated_text(draw, text: str, numbers=HOSTILE_NUMBERS) -> bytes:
    """A valid file's text with one hostile change."""
    how = draw(st.sampled_from(TEXT_MUTATIONS))
    lines = text.splitlines(keepends=True)
    at = draw(st.integers(0, 10 ** 6))
    if how == "number":
        return _replace_number(text, at, draw(st.sampled_from(numbers))).encode()
    if how == "drop_line":
        return "".join(lines[:at % len(lines)] + lines[at % len(lines) + 1:]).encode()
    if how == "dup_line":
        i = at % len(lines)
        return "".join(lines[:i + 1] + lines[i:]).encode()
    data = text.encode()
    i = at % len(data)
    if how == "cut":
        return data[:i]
    return data[:i] + draw(st.binary(min_size=1, max_size=8)) + data[i + 8:]


# ---- world files ------------------------------------------------------------------------

WORLD_COMMANDS = {
    "check": lambda p, out: ["world", "check", p, "--json"],
    "run": lambda p, out: ["run", p, *POINT_TEACHER, "--max-steps", "30", "--json"],
    "show": lambda p, out: ["world", "show", p, "--out", out / "w.png"],
}


def test_hostile_world_files(tmp_path_factory, capfd):
    outcomes = []

    @SETTINGS
    @given(data=mutated_text(WORLD), command=st.sampled_from(sorted(WORLD_COMMANDS)))
    def example(data, command):
        folder = tmp_path_factory.mktemp("world")
        path = folder / "w.toml"
        path.write_bytes(data)
        o = attempt(WORLD_COMMANDS[command](path, folder), capfd)
        png = folder / "w.png"
        whole = not png.exists() or (o.code == 0 and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n")
        outcomes.append(_with_leftover(o, temp_files(folder) or ([] if whole else ["w.png"])))
    example()
    verdict("world", outcomes)


def _with_leftover(o: Outcome, names: list[str]) -> Outcome:
    return Outcome(**{**o.__dict__, "leftover": ", ".join(names)}) if names else o


# ---- URDF files -------------------------------------------------------------------------

URDF = urdf_path().read_text()


def test_hostile_urdfs(tmp_path_factory, capfd):
    outcomes = []

    @SETTINGS
    @given(data=mutated_text(URDF))
    def example(data):
        folder = tmp_path_factory.mktemp("urdf")
        path = folder / "t.urdf"
        path.write_bytes(data)
        o = attempt(["robot", "straight", "--distance", "0.3", "--speed", "0.2", "--urdf", path,
                     "--json"], capfd)
        outcomes.append(_with_leftover(o, temp_files(folder)))
    example()
    verdict("urdf", outcomes)


# ---- results journals -------------------------------------------------------------------

@pytest.fixture(scope="module")
def journal_text(tmp_path_factory):
    """A finished eval's journal of the duo world (header and 2 rows) and the world file."""
    folder = tmp_path_factory.mktemp("journal")
    world = folder / "duo.toml"
    world.write_text(WORLD)
    results = folder / "r.jsonl"
    assert cli(["eval", world, *POINT_TEACHER, "--workers", "1", "--no-progress", "--results",
                results]) == 0
    return results.read_text(), world


JSON_VALUES = st.sampled_from([None, "x", "", -1, 0, 1e308, -1e308, 10 ** 30, 2 ** 53, [], {}, True,
                               [1, 2], {"a": 1}, 0.5, "NaN", "success", "error"])


@st.composite
def mutated_journal(draw, text: str) -> bytes:
    lines = text.splitlines()
    how = draw(st.sampled_from(["field", "field", "drop_field", "line", "header", "bytes", "flip", "other_job"]))
    i = draw(st.integers(1, len(lines) - 1))
    if how == "flip":  # one bit of one byte
        data = bytearray(text.encode())
        data[draw(st.integers(0, len(data) - 1))] ^= 1 << draw(st.integers(0, 7))
        return bytes(data)
    if how == "other_job":  # a row of another world or other options, or a header of more fields
        lines = lines[:i] + [_other_job(json.loads(lines[i]), draw(st.booleans()))] + lines[i:]
        if draw(st.booleans()):
            lines[0] = json.dumps({**json.loads(HEADER_LINE), "job": "lab"})
    elif how in ("field", "drop_field"):
        row = json.loads(lines[i])
        name = draw(st.sampled_from(sorted(row) + ["trajectory"]))
        if how == "drop_field":
            row.pop(name, None)
        else:
            row[name] = draw(JSON_VALUES)
        lines[i] = json.dumps(row)
    elif how == "line":
        op = draw(st.sampled_from(["drop", "dup", "swap", "blank", "cut"]))
        op = draw(st.sampled_from([op, "cut_middle"])) if op == "cut" and len(lines) > 2 else op
        lines = {"drop": lines[:i] + lines[i + 1:], "dup": lines[:i + 1] + lines[i:],
                 "cut_middle": lines[:1] + [lines[1][:draw(st.integers(0, len(lines[1]) - 1))]] + lines[2:],
                 "swap": lines[:i - 1] + [lines[i], lines[i - 1]] + lines[i + 1:],
                 "blank": lines[:i] + [""] + lines[i:],
                 "cut": lines[:i] + [lines[i][:draw(st.integers(0, len(lines[i])))]]}[op]
        if op == "cut":
            return ("\n".join(lines)).encode()
    elif how == "header":
        lines[0] = draw(st.sampled_from(["", "{}", HEADER_LINE.replace("1}", "2}"), '{"bulletnav": 1}',
                                         HEADER_LINE[:-3], "[]"]))
    else:
        return draw(mutated_text(text))
    return ("\n".join(lines) + "\n").encode()


def _other_job(row: dict, other_world: bool) -> str:
    """The row of a job this eval does not run: another world's, or other options' (seed)."""
    world = "elsewhere" if other_world else row["world"]
    key = f"{world}/{row['task']}/{'f' * 16}"
    return json.dumps({**row, "world": world, "key": key, "seed": row["seed"] + 7})


def test_hostile_results_journals(journal_text, tmp_path_factory, capfd):
    text, world = journal_text
    outcomes = []

    @SETTINGS
    @given(data=mutated_journal(text))
    def example(data):
        folder = tmp_path_factory.mktemp("results")
        path = folder / "r.jsonl"
        path.write_bytes(data)
        o = attempt(["eval", world, *POINT_TEACHER, "--workers", "1", "--no-progress", "--json",
                     "--results", path], capfd)
        outcomes.append(_with_leftover(o, temp_files(folder) + _journal_leftover(o, path, data)))
    example()
    verdict("journal", outcomes)


def _journal_leftover(o: Outcome, path: Path, before: bytes) -> list[str]:
    """Refused: the file as it was. Run: a whole journal, header first, every row it held
    kept (issue 25), each key once, and this eval's two runs last, in order; no lock left."""
    if journal_lock.lock_path(path).exists():
        return ["the journal's lock file left behind"]
    if o.code == 2:
        return [] if path.read_bytes() == before else ["r.jsonl changed though refused"]
    if o.code not in (0, 1):
        return []
    try:
        keys = [r["key"] for r in read_journal(path).rows]
        earlier = path.with_name("before.jsonl")
        earlier.write_bytes(before)
        lost = {r["key"] for r in read_journal(earlier).rows} - set(keys)
    except Exception as err:
        return [f"r.jsonl: {err}"]
    ok = path.read_text().startswith(HEADER_LINE + "\n") and len(set(keys)) == len(keys) and not lost
    return [] if ok and [k.split("/")[:2] for k in keys[-2:]] == [["duo", "0"], ["duo", "1"]] else [
        f"r.jsonl not the whole journal (lost {sorted(lost)})"]


# ---- .npz datasets ----------------------------------------------------------------------

@pytest.fixture(scope="module")
def dataset(tmp_path_factory):
    path = tmp_path_factory.mktemp("data") / "d.npz"
    assert cli(["data", "reactive", "--size", "3", "--worlds", "1", "--sensor", "analytic",
                "--out", path]) == 0
    with np.load(path) as data:
        return {k: data[k] for k in data.files}, path.read_bytes()


ARRAY_CHANGES = ("nan", "inf", "huge", "negative", "scale", "dtype", "shape", "empty", "drop", "object")


def _changed(a: np.ndarray, how: str, draw) -> np.ndarray | None:
    a = a.copy()
    if how == "drop":
        return None
    if a.dtype.kind not in "fiub":
        return a
    if how in ("nan", "inf", "huge", "negative") and a.size:
        a = a.astype(float)
        a.flat[draw(st.integers(0, a.size - 1))] = {"nan": np.nan, "inf": np.inf, "huge": 1e300,
                                                    "negative": -5.0}[how]
        return a
    if how == "scale":
        return a * 1e6
    if how == "dtype":
        return a.astype(draw(st.sampled_from(["complex128", "datetime64[s]", "float16", "int8", "U3",
                                              "bool"])))
    if how == "shape":
        return a.reshape(-1) if a.ndim > 1 else np.stack([a, a], axis=-1)
    if how == "empty":
        return a[:0]
    return np.array([object()] * max(1, len(a)), dtype=object)  # needs pickle to load


@st.composite
def mutated_dataset(draw, arrays: dict, raw: bytes) -> bytes | dict:
    if draw(st.integers(0, 4)) == 0:  # the file's bytes damaged
        i = draw(st.integers(0, len(raw) - 1))
        return raw[:i] + draw(st.binary(min_size=1, max_size=16)) + raw[i + 16:]
    name = draw(st.sampled_from(sorted(arrays)))
    changed = _changed(arrays[name], draw(st.sampled_from(ARRAY_CHANGES)), draw)
    out = {k: v for k, v in arrays.items() if k != name}
    if changed is not None:
        out[name] = changed
    return out


def test_hostile_datasets(dataset, tmp_path_factory, capfd):
    arrays, raw = dataset
    outcomes = []

    @SETTINGS
    @given(data=mutated_dataset(arrays, raw))
    def example(data):
        folder = tmp_path_factory.mktemp("npz")
        path = folder / "d.npz"
        if isinstance(data, bytes):
            path.write_bytes(data)
        else:
            np.savez(path, **data)
        out = folder / "w.safetensors"
        o = attempt(["train", "--net", "reactive", "--algo", "rprop", "--epochs", "3", "--data", path,
                     "--out", out], capfd)
        whole = not out.exists() or (o.code == 0 and _loads_weights(out))
        outcomes.append(_with_leftover(o, temp_files(folder) + ([] if whole else ["w.safetensors"])))
    example()
    verdict("dataset", outcomes)


def _loads_weights(path: Path) -> bool:
    from bulletnav.nets.weights import load_weights
    try:
        load_weights(path)
        return True
    except Exception:
        return False


# ---- weights headers --------------------------------------------------------------------

SHIPPED = (models_dir() / "context-36-18-12-rprop.safetensors").read_bytes()


@st.composite
def mutated_weights(draw) -> bytes:
    """The shipped context net with its safetensors header (8-byte length, JSON) changed."""
    n = int.from_bytes(SHIPPED[:8], "little")
    header, body = json.loads(SHIPPED[8:8 + n]), SHIPPED[8 + n:]
    how = draw(st.sampled_from(["dtype", "shape", "offsets", "metadata", "length", "cut", "json"]))
    tensors = sorted(k for k in header if k != "__metadata__")
    t = header[draw(st.sampled_from(tensors))]
    if how == "dtype":
        t["dtype"] = draw(st.sampled_from(["F16", "F64", "I64", "BOOL", "U8", "XX", 3]))
    elif how == "shape":
        t["shape"] = draw(st.sampled_from([[], [0], [-1, 18], [10 ** 12, 18], [18, 36, 1], "x", [2.5]]))
    elif how == "offsets":
        t["data_offsets"] = draw(st.sampled_from([[0, 0], [10 ** 15, 10 ** 15 + 4], [-4, 0], [8, 4], [0]]))
    elif how == "metadata":
        meta = header.setdefault("__metadata__", {})
        key = draw(st.sampled_from(sorted(meta) + ["format", "kind"]))
        meta[key] = draw(st.sampled_from(["", "x" * 1000, "context", "tricycle", "{}", "nan", "-1"]))
    blob = json.dumps(header).encode()
    if how == "json":
        blob = blob[:draw(st.integers(0, len(blob)))]
    length = len(blob)
    if how == "length":
        length = draw(st.sampled_from([0, 1, len(blob) + 1, len(blob) - 1, 2 ** 63, len(SHIPPED)]))
    data = length.to_bytes(8, "little") + blob + body
    return data[:draw(st.integers(0, len(data)))] if how == "cut" else data


def test_hostile_weights_headers(tmp_path_factory, capfd, world):
    outcomes = []

    @SETTINGS
    @given(data=mutated_weights())
    def example(data):
        folder = tmp_path_factory.mktemp("weights")
        path = folder / "m.safetensors"
        path.write_bytes(data)
        o = attempt(["run", world, "--navigator", "context", "--robot", "point", "--sonar", "ideal",
                     "--model", path, "--max-steps", "20", "--json"], capfd)
        outcomes.append(_with_leftover(o, temp_files(folder)))
    example()
    verdict("weights", outcomes)


# ---- numeric options ---------------------------------------------------------------------

def _option_commands(world: str, data: Path, out: Path) -> dict:
    run = ["run", world, *POINT_TEACHER, "--max-steps", "30", "--json"]
    trike = ["run", world, "--navigator", "teacher", "--robot", "tricycle", "--dynamics", "kinematic",
             "--sonar", "ideal", "--max-steps", "30", "--json"]
    train = ["train", "--net", "reactive", "--algo", "rprop", "--data", data, "--out", out / "w.safetensors"]
    generate = ["data", "reactive", "--sensor", "analytic", "--out", out / "d.npz"]
    return {"--dt": trike, "--speed": trike, "--step": run, "--max-steps": run, "--seed": run,
            "--task": run, "--epochs": train, "--hidden": [*train, "--epochs", "2"],
            "--size": [*generate, "--worlds", "1"], "--worlds": [*generate, "--size", "2"],
            "--heading": ["robot", "straight", "--distance", "0.3", "--speed", "0.2", "--json"],
            "--distance": ["robot", "straight", "--speed", "0.2", "--json"]}


SPECIAL_VALUES = HOSTILE_NUMBERS + ["999999999999", "", " ", "0x10", "1_0", "+5", "1e400", "3.5",
                                   "١٢", "1e-320"]
SCALES = {"--distance": 50, "--size": 50, "--worlds": 50, "--epochs": 50, "--hidden": 50}  # [unit]
# of the option: around these, the work grows with the value (50 m driven is 2.5 s)


def option_values(option: str):
    """Hostile specials, and numbers around the valid range (the specials go beyond it)."""
    scale = SCALES.get(option, 1000)
    return st.one_of(st.sampled_from(SPECIAL_VALUES), st.floats(-scale, scale).map(repr),
                     st.integers(-scale, scale).map(str))


NEEDED = {"--epochs": "2", "--distance": "0.3"}  # required options: a valid value when not the one tried


def _rejected_by_bounds(option: str, value: str) -> bool:
    """A number the Bounds of the other branch reject (today: accepted, and the work can
    take hours): huge values (>= 1e6), --dt above 1 s."""
    try:
        number = float(value)
    except ValueError:
        return False
    return abs(number) >= 1e6 or (option == "--dt" and number > 1)


def test_hostile_numeric_options(dataset, tmp_path_factory, capfd, world):
    _, raw = dataset
    outcomes = []

    @SETTINGS
    @given(data=st.data(), option=st.sampled_from(sorted(_option_commands("", Path(), Path()))))
    def example(data, option):
        value = data.draw(option_values(option))
        folder = tmp_path_factory.mktemp("option")
        (folder / "d.npz").write_bytes(raw)
        argv = _option_commands(world, folder / "d.npz", folder)[option]
        needed = [a for name, v in NEEDED.items() if name != option and name in _NEEDS[argv[0]]
                  for a in (name, v)]
        limit = OPEN_HANG if _rejected_by_bounds(option, value) else HANG
        o = attempt([*argv, *needed, f"{option}={value}"], capfd, limit)
        outcomes.append(_with_leftover(o, temp_files(folder)))
    example()
    verdict("option", outcomes)


_NEEDS = {"train": {"--epochs"}, "robot": {"--distance"}, "run": set(), "data": set()}


# ---- output paths (issue 25) --------------------------------------------------------------

OUTPUT_KINDS = ("device", "fifo", "link-to-device", "folder", "dangling-link", "regular", "long",
                "missing-parent", "file-parent", "odd-name")
OUTPUT_COMMANDS = {  # command -> (argv writing `out`, suffix, the magic bytes of a whole output)
    "world random": (lambda world, out: ["world", "random", "--seed", "2", "--out", out], ".toml", b"name = "),
    "world show": (lambda world, out: ["world", "show", world, "--out", out], ".png", b"\x89PNG"),
    "run --record": (lambda world, out: ["run", world, *POINT_TEACHER, "--max-steps", "20",
                                         "--record", out], ".rrd", b"RRF2"),
}
ODD_NAMES = ["-x", " x", "x\ny", "é-ü", "x y", "..x", "#x", "x" * 200]


@st.composite
def output_path(draw, folder: Path, suffix: str) -> Path:
    """An output path of one hostile kind, made in `folder` (devices, FIFOs, links, ...)."""
    kind = draw(st.sampled_from(OUTPUT_KINDS))
    path = folder / f"out{suffix}"
    if kind in ("device", "link-to-device"):
        if kind == "device":
            os.mknod(path, stat.S_IFCHR | 0o666, os.stat("/dev/null").st_rdev)
        else:
            path.symlink_to("/dev/null")
    elif kind == "fifo":
        os.mkfifo(path)
    elif kind == "folder":
        path.mkdir()
    elif kind == "dangling-link":
        path.symlink_to(folder / "nowhere" / "x")
    elif kind == "regular":
        path.write_bytes(b"old")
    elif kind == "long":
        path = folder / ("a" * (draw(st.integers(240, 260)) - len(suffix)) + suffix)
    elif kind == "missing-parent":
        path = folder / "no" / f"out{suffix}"
    elif kind == "file-parent":
        (folder / "f").write_text("a file")
        path = folder / "f" / f"out{suffix}"
    else:
        path = folder / (draw(st.sampled_from(ODD_NAMES)) + suffix)
    return path


def _kinds(path: Path) -> tuple[int | None, int | None]:
    """The file type of `path` itself and of what it leads to (None: absent)."""
    own = stat.S_IFMT(os.lstat(path).st_mode) if os.path.lexists(path) else None
    return own, stat.S_IFMT(os.stat(path).st_mode) if os.path.exists(path) else None


def _output_leftover(o: Outcome, path: Path, before: tuple, magic: bytes) -> list[str]:
    """A special file (or a link to one) untouched; exit 0: a whole regular file; exit 2:
    a regular file as it was."""
    if before[1] is not None and not stat.S_ISREG(before[1]) and _kinds(path) != before:
        return [f"{path.name}: a special file replaced"]
    if o.code == 0 and not (path.is_file() and path.read_bytes().startswith(magic)):
        return [f"{path.name}: not a whole output"]
    if o.code == 2 and stat.S_ISREG(before[0] or 0) and path.read_bytes() != b"old":
        return [f"{path.name}: changed though refused"]
    return []


def test_hostile_output_paths(tmp_path_factory, capfd, world):
    outcomes = []

    @SETTINGS
    @given(data=st.data(), command=st.sampled_from(sorted(OUTPUT_COMMANDS)))
    def example(data, command):
        argv, suffix, magic = OUTPUT_COMMANDS[command]
        folder = tmp_path_factory.mktemp("output")
        path = data.draw(output_path(folder, suffix))
        before = _kinds(path)
        o = attempt(argv(world, path), capfd)
        outcomes.append(_with_leftover(o, temp_files(folder) + _output_leftover(o, path, before, magic)))
    example()
    verdict("output path", outcomes)


def test_suite_inputs_are_valid_before_mutation(journal_text, dataset, capfd, world, tmp_path):
    """The unmutated inputs pass: every failure above comes from its mutation."""
    text, journal_world = journal_text
    (tmp_path / "r.jsonl").write_text(text)
    (tmp_path / "d.npz").write_bytes(dataset[1])
    (tmp_path / "t.urdf").write_text(URDF)
    (tmp_path / "m.safetensors").write_bytes(SHIPPED)
    for argv in (["run", world, *POINT_TEACHER, "--max-steps", "30", "--json"],
                 ["robot", "straight", "--distance", "0.3", "--speed", "0.2", "--urdf", tmp_path / "t.urdf"],
                 ["eval", journal_world, *POINT_TEACHER, "--workers", "1", "--no-progress", "--results",
                  tmp_path / "r.jsonl"],
                 ["train", "--net", "reactive", "--algo", "rprop", "--epochs", "3", "--data",
                  tmp_path / "d.npz", "--out", tmp_path / "w.safetensors"],
                 ["run", world, "--navigator", "context", "--robot", "point", "--sonar", "ideal",
                  "--model", tmp_path / "m.safetensors", "--max-steps", "20", "--json"]):
        o = attempt(argv, capfd)
        assert o.code in (0, 1) and not o.problem, (argv, o.problem)


# ---- URDF meshes (issue 25) ---------------------------------------------------------------

FORK_BOX = '<geometry><box size="0.05 0.07 0.01"/></geometry>'
_TETRA = np.array([[[0, 0, 0], [0.05, 0, 0], [0, 0.05, 0]], [[0, 0, 0], [0, 0.05, 0], [0, 0, 0.05]],
                   [[0, 0, 0], [0, 0, 0.05], [0.05, 0, 0]], [[0.05, 0, 0], [0, 0, 0.05], [0, 0.05, 0]]],
                  np.float32)
STL = b"\0" * 80 + struct.pack("<I", 4) + b"".join(struct.pack("<12fH", 0, 0, 0, *t.ravel(), 0) for t in _TETRA)
OBJ = "v 0 0 0\nv 0.05 0 0\nv 0 0.05 0\nv 0 0 0.05\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"
MESH_NAMES = ["fork.stl", "fork.obj", "fork.dae", "fork.ply", "fork", "/etc/passwd", "/dev/zero", ".",
              "missing.stl", "package://x/fork.stl", "file://fork.stl", "fork\x1b[31m.stl", "../fork.stl"]
COUNTS = [0, 1, 3, 5, 2**31 - 1, 2**32 - 1, 85_899_346, 85_899_347]


def _urdf_with(filename: str) -> str:
    at = URDF.index(FORK_BOX, URDF.index("<collision>", URDF.index('<link name="steering_fork">')))
    return URDF[:at] + f'<geometry><mesh filename="{filename}"/></geometry>' + URDF[at + len(FORK_BOX):]


@st.composite
def mutated_mesh(draw) -> tuple[str, bytes]:
    """(the mesh's name in the URDF, the bytes of fork.stl / fork.obj) with one hostile change."""
    how = draw(st.sampled_from(("count", "wrap", "float", "cut", "bytes", "name", "obj")))
    data = STL
    if how == "wrap":  # 84 + 50 n wraps to the file's size in 32 bits: PyBullet segfaulted
        data = b"\0" * 80 + struct.pack("<I", 85_899_346) + draw(st.binary(min_size=4, max_size=4))
    elif how == "count":
        data = STL[:80] + struct.pack("<I", draw(st.sampled_from(COUNTS))) + STL[84:]
    elif how == "float":
        at = 84 + 50 * draw(st.integers(0, 3)) + 12 + 4 * draw(st.integers(0, 8))
        data = STL[:at] + struct.pack("<f", draw(st.sampled_from([np.nan, np.inf, 3e38, 0.0]))) + STL[at + 4:]
    elif how in ("cut", "bytes"):
        i = draw(st.integers(0, len(STL) - 1))
        data = STL[:i] if how == "cut" else STL[:i] + draw(st.binary(min_size=1, max_size=8)) + STL[i + 8:]
    elif how == "obj":
        return "fork.obj", draw(mutated_text(OBJ))
    name = draw(st.sampled_from(MESH_NAMES)) if how == "name" else "fork.stl"
    return name, data


def test_hostile_urdf_meshes(tmp_path_factory, capfd):
    outcomes = []

    @SETTINGS
    @given(mesh=mutated_mesh())
    def example(mesh):
        name, data = mesh
        folder = tmp_path_factory.mktemp("mesh")
        (folder / ("fork.obj" if name == "fork.obj" else "fork.stl")).write_bytes(data)
        path = folder / "t.urdf"
        path.write_text(_urdf_with(name.replace("&", "&amp;").replace("\x1b", "&#x1b;")))
        o = attempt(["robot", "straight", "--distance", "0.3", "--speed", "0.2", "--urdf", path, "--json"],
                    capfd)
        printable = all(line.isprintable() for line in o.err.splitlines())
        outcomes.append(_with_leftover(o, temp_files(folder)) if printable
                        else Outcome(**{**o.__dict__, "crash": f"raw control characters: {o.err!r}"}))
    example()
    verdict("urdf mesh", outcomes)


# ---- the Gym API (issue 25) -----------------------------------------------------------------

HOSTILE_VALUES = [0, -1, 1, 2, 3, 99, -0.0, 0.2, 2.9, 1e308, float("nan"), float("inf"), True, False, "2", None,
                  [1], np.int64(1), np.float64(0.2), np.array(1), 2**64]
KEYWORDS = ("dt", "speed", "step", "max_steps", "task", "context")


def _gym_raises(call) -> str:
    """"" if call() returned, else the ValueError's message; any other exception escapes."""
    try:
        call()
    except ValueError as err:
        message = str(err)
        assert message.split(":")[0] in ("SonarNavEnv", "reset", "step"), message
        return message
    return ""


def test_hostile_gym_inputs():
    from bulletnav.runner.gym_env import SonarNavEnv
    from bulletnav.runner.gym_vector import SonarNavVectorEnv

    single, vector = SonarNavEnv(robot="point", world="sim-1-scatter"), \
        SonarNavVectorEnv(2, robot="point", world="sim-1-scatter")

    @SETTINGS
    @given(key=st.sampled_from(KEYWORDS), value=st.sampled_from(HOSTILE_VALUES),
           task=st.sampled_from(HOSTILE_VALUES), action=st.sampled_from(HOSTILE_VALUES))
    def example(key, value, task, action):
        _gym_raises(lambda: SonarNavEnv(robot="tricycle", world="sim-1-scatter", **{key: value}).close())
        refused = _gym_raises(lambda: single.reset(seed=0, options={"task": task}))
        if not refused and task is not None:  # None: a task drawn at random
            assert single._info()["task"] == single.current_task == task, task
        single.reset(seed=0)
        vector.reset(seed=0)
        one = _gym_raises(lambda: single.step(action))
        many = _gym_raises(lambda: vector.step(np.array([action, 0], dtype=object)))
        assert one == many, (action, one, many)
    example()
