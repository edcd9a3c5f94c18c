"""What every subcommand shares: one-line errors, exit codes, clean JSON stdout.

Exit codes (docs/spec.md §2.1): 0 success, 1 the work ran and found a failure,
2 bad input; 130 interrupted (Ctrl-C), 143 terminated (SIGTERM, handled like
Ctrl-C: one line, workers stopped, a campaign's results file intact).

With --json exactly one JSON document reaches stdout: while a
handler runs, file descriptor 1 is pointed at stderr, so library banners and
stray prints (PyBullet writes some from C) cannot reach it.
"""
from __future__ import annotations

import argparse
import contextlib
import math
import os
import signal
import sys
import threading
from collections.abc import Iterator
from pathlib import Path
from typing import Any, TextIO

from bulletnav.core.params import POINT_RADIUS
from bulletnav.errors import Terminated, UserError
from bulletnav.fileio import PLOT_FORMATS, atomic_write_bytes, atomic_write_text, dumps_json, plot_format  # noqa: F401 (re-exported)
from bulletnav.runner.dask_backend import check_address, connect
from bulletnav.runner.journal import read_journal
from bulletnav.runner.options import BOUNDS

EXIT_OK, EXIT_FAILURE, EXIT_BAD_INPUT = 0, 1, 2
MAX_WORKERS = 256  # --workers: processes of a campaign's pool
EXIT_INTERRUPTED, EXIT_TERMINATED = 130, 143  # 128 + SIGINT, 128 + SIGTERM


class ArgParser(argparse.ArgumentParser):
    """argparse with a one-line error (argparse prints usage plus a line)."""

    def error(self, message: str) -> None:  # type: ignore[override]
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        raise SystemExit(EXIT_BAD_INPUT)


class _Out:
    """Where JSON goes: the real stdout, saved before fd 1 was redirected."""
    stream: TextIO | None = None


@contextlib.contextmanager
def stdout_to_stderr() -> Iterator[None]:
    """Point fd 1 at stderr for the duration; JSON goes to the saved fd."""
    sys.stdout.flush()
    saved = os.dup(1)
    os.dup2(2, 1)
    _Out.stream = os.fdopen(os.dup(saved), "w", encoding="utf-8")
    try:
        yield
    finally:
        sys.stdout.flush()
        os.dup2(saved, 1)
        os.close(saved)
        _Out.stream.flush()
        _Out.stream.close()
        _Out.stream = None


def emit_json(doc: Any) -> None:
    """Write one JSON document (sorted keys: same input, same bytes)."""
    stream = _Out.stream or sys.stdout
    stream.write(dumps_json(doc))
    stream.flush()


def say(text: str, use_json: bool) -> None:
    """A command's human result: on stdout, or on stderr under --json (stdout is the JSON's).
    Diagnostics (warnings, progress, errors) always go to stderr."""
    print(text, file=sys.stderr if use_json else sys.stdout, end="" if text.endswith("\n") else "\n", flush=True)


def run_handler(args: argparse.Namespace) -> int:
    """Call args.func(args); UserError -> one line on stderr and exit 2."""
    use_json = bool(getattr(args, "json", False))
    try:
        with sigterm_raises(), (stdout_to_stderr() if use_json else contextlib.nullcontext()):
            return int(args.func(args) or 0)
    except UserError as err:
        sys.stderr.write(f"bulletnav: error: {_one_line(str(err))}\n")
        return EXIT_BAD_INPUT
    except Terminated:
        sys.stderr.write("bulletnav: terminated\n")
        return EXIT_TERMINATED
    except KeyboardInterrupt:
        sys.stderr.write("bulletnav: interrupted\n")
        return EXIT_INTERRUPTED


@contextlib.contextmanager
def sigterm_raises() -> Iterator[None]:
    """While a command runs, SIGTERM raises Terminated (a KeyboardInterrupt): the clean-up
    of Ctrl-C runs. Signal handlers belong to the main thread; elsewhere nothing changes."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGTERM, _terminate)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def _terminate(signum, frame) -> None:
    signal.signal(signal.SIGTERM, signal.SIG_DFL)  # a second SIGTERM ends the process outright
    raise Terminated()


def _one_line(text: str) -> str:
    return " ".join(text.split())


# ---- option types that fail with a clean message ---------------------------

def positive_float(text: str) -> float:
    value = finite_float(text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f"must be > 0, got {text!r}")
    return value


def finite_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"must be finite, got {text!r}")
    return value


def int_in(low: int, high: int | None = None):
    """An option type: an integer in [low, high] (high None: no upper bound); the
    message states the bound that was broken."""
    bound = f">= {low}" if high is None else f"within [{low}, {high}]"

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
        if value < low or (high is not None and value > high):
            raise argparse.ArgumentTypeError(f"must be {bound}, got {text!r}")
        return value
    return parse


def nonneg_int(text: str) -> int:
    return int_in(0)(text)


def worker_count(text: str) -> int:
    return int_in(1, MAX_WORKERS)(text)


def positive_int(text: str) -> int:
    return int_in(1)(text)


def point_radius(text: str) -> float:
    """--point-radius M: the point robot's size [m], within runner/options.BOUNDS."""
    value = finite_float(text)
    low, high, unit = BOUNDS["point_radius"]
    if not low <= value <= high:
        raise argparse.ArgumentTypeError(f"must lie in [{low:g}, {high:g}] {unit}, got {text!r}")
    return value


def add_point_radius(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--point-radius", type=point_radius, default=POINT_RADIUS, metavar="M",
                        help="the point robot's radius [m]: its steps collide as swept capsules "
                             "(default 0: a point, each step a swept segment)")


def add_json(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--json", action="store_true", help="one JSON document on stdout")


def add_scheduler(parser: argparse.ArgumentParser) -> None:
    """--scheduler ADDRESS: run the campaign on a dask.distributed cluster (optional extra)."""
    parser.add_argument("--scheduler", metavar="ADDRESS", default=None, type=scheduler_address,
                        help="run on the dask.distributed scheduler at ADDRESS (e.g. tcp://host:8786; "
                        "--workers then does not apply); default: a local process pool")
    parser.add_argument("--connect-timeout", metavar="S", default=None, type=connect_timeout,
                        help="give up connecting to --scheduler after S seconds, a worker "
                        f"included (default 5, at most {MAX_CONNECT_TIMEOUT:g})")


MAX_CONNECT_TIMEOUT = 3600.0  # [s]


def add_batch(parser: argparse.ArgumentParser) -> None:
    """--batch on|off: the batched runner where it applies (runner/batch_jobs.py)."""
    parser.add_argument("--batch", choices=("on", "off"), default="on",
                        help="on (default): run the net navigators on the ideal-sonar kinematic robots "
                        "many episodes at a time in numpy (same results); off: one episode at a time")


def scheduler_address(text: str) -> str:
    """[SCHEME://]HOST:PORT, checked for syntax before dask is imported or anything runs."""
    try:
        return check_address(text)
    except ValueError as err:
        raise argparse.ArgumentTypeError(f"{text!r}: {err}") from None


def connect_timeout(text: str) -> float:
    value = positive_float(text)
    if value > MAX_CONNECT_TIMEOUT:
        raise argparse.ArgumentTypeError(f"must be <= {MAX_CONNECT_TIMEOUT:g} s, got {text!r}")
    return value


@contextlib.contextmanager
def scheduler_from(args: argparse.Namespace) -> Iterator[Any]:
    """The dask cluster of --scheduler (None without), connected before any output is
    made; its client is closed on the way out, however the command ends."""
    if not getattr(args, "scheduler", None):
        yield None
        return
    executor = connect(args.scheduler, getattr(args, "connect_timeout", None))
    try:
        yield executor
    finally:
        executor.close()


def add_seed(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--seed", type=nonneg_int, default=0, help="random seed (default 0)")


def writable_path(path: str | Path, option: str) -> Path:
    """Check an output file's path: not a folder, in a folder that exists and is
    writable; UserError otherwise."""
    p = Path(path)
    if p.is_dir():
        raise UserError(f"{option} {p}: is a folder, expected a file name")
    parent = p.parent if str(p.parent) else Path(".")
    if not parent.is_dir():
        raise UserError(f"{option} {p}: folder {parent} does not exist")
    if not os.access(parent, os.W_OK):
        raise UserError(f"{option} {p}: folder {parent} is not writable")
    return p



def plot_path(path: str | Path, option: str) -> tuple[Path, str]:
    """A figure file to write and its format, from its extension (png, svg, pdf); any
    other extension is a UserError before anything runs."""
    p = writable_path(path, option)
    try:
        return p, plot_format(p)
    except ValueError as err:
        raise UserError(f"{option} {p}: {err}") from None


def add_plot_format(parser: argparse.ArgumentParser) -> None:
    """--plot-format for commands that write their figures into a folder under fixed names."""
    parser.add_argument("--plot-format", choices=PLOT_FORMATS, default="png",
                        help="file format of the figures (default png)")


def results_path(path: str | Path, option: str) -> Path:
    """A results journal to write: its folder writable, and a file there already a journal."""
    p = writable_path(path, option)
    check_journal(p, option)
    return p


def check_journal(path: Path, option: str) -> None:
    """An existing file that is not a results journal, or a damaged one, is refused now,
    before anything runs or is written (runner/journal.py)."""
    if not (path.exists() or path.is_symlink()):
        return
    try:
        read_journal(path)
    except UserError as err:
        raise UserError(f"{option} {err}") from None
