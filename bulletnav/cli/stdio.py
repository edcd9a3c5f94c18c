"""The process's ends: the JSON stdout, and SIGTERM that always ends the process.

With --json exactly one JSON document reaches stdout: while a handler runs, file
descriptor 1 is pointed at stderr, so library banners and stray prints (PyBullet
writes some from C) cannot reach it; the document is written to the saved
descriptor unbuffered, so a full stdout (`>/dev/full`) is one error now, not a
second one when Python flushes at exit.

SIGTERM raises Terminated (a KeyboardInterrupt) so that the clean-up of Ctrl-C runs.
Python runs a signal handler only between bytecodes of the main thread: a main thread
blocked inside a C call (a library's flush waiting for a writer thread that died, a
write to a hung device) would never see it, and the process would ignore SIGTERM. So
the C-level handler also wakes a watchdog thread (signal.set_wakeup_fd), which ends
the process with 143 if the clean-up has not ended it within TERM_GRACE seconds.
"""
from __future__ import annotations

import contextlib
import os
import signal
import sys
import threading
from collections.abc import Iterator
from typing import Any

from bulletnav.errors import Terminated
from bulletnav.fileio import dumps_json, output_error

EXIT_TERMINATED = 143  # 128 + SIGTERM
TERM_GRACE = 10.0  # [s] from SIGTERM to the end of the process, however stuck its main thread


class _Out:
    """Where JSON goes: a duplicate of the real stdout, saved before fd 1 was redirected."""
    fd: int | None = None


@contextlib.contextmanager
def stdout_to_stderr() -> Iterator[None]:
    """Point fd 1 at stderr for the duration; JSON goes to the saved fd."""
    sys.stdout.flush()
    saved = os.dup(1)
    os.dup2(2, 1)
    _Out.fd = saved
    try:
        yield
    finally:
        with contextlib.suppress(OSError):
            sys.stdout.flush()
        os.dup2(saved, 1)
        os.close(saved)
        _Out.fd = None


class _NamedStdout:
    """sys.stdout whose refused writes (a full or closed stdout) are OutputFileErrors
    naming stdout, as emit_json's are; everything else is the stream's."""

    def __init__(self, stream) -> None:
        self._stream = stream

    def write(self, text: str) -> int:
        try:
            return self._stream.write(text)
        except OSError as err:
            _discard_stdout()
            raise output_error(err, "stdout") from None

    def flush(self) -> None:
        try:
            self._stream.flush()
        except OSError as err:
            _discard_stdout()
            raise output_error(err, "stdout") from None

    def __getattr__(self, name: str) -> Any:
        return getattr(self._stream, name)


@contextlib.contextmanager
def stdout_named() -> Iterator[None]:
    """While a command runs, a print to a stdout that refuses it names stdout."""
    saved = sys.stdout
    sys.stdout = _NamedStdout(saved)
    try:
        yield
    finally:
        sys.stdout = saved


def emit_json(doc: Any) -> None:
    """Write one JSON document (sorted keys: same input, same bytes); a stdout that refuses
    it (full, closed) is an OutputFileError naming stdout."""
    text = dumps_json(doc)
    try:
        if _Out.fd is None:
            sys.stdout.write(text)
            sys.stdout.flush()
            return
        data = text.encode("utf-8")
        while data:
            data = data[os.write(_Out.fd, data):]
    except OSError as err:
        _discard_stdout()
        raise output_error(err, "stdout") from None


def _discard_stdout() -> None:
    """Drop what sys.stdout still buffers and send the rest to /dev/null, so that the exit
    does not fail to flush it a second time."""
    with contextlib.suppress(OSError, ValueError):
        null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(null, sys.stdout.fileno())
        os.close(null)


def stdout_failure(err: OSError, use_json: bool) -> str:
    """The one line for a refused write to stdout (emit_json's, or a print's), or "" if
    `err` is about another file; what stdout still buffers is dropped."""
    if err.filename != "stdout":
        return ""
    _discard_stdout()
    what = "--json: cannot write the JSON document to stdout" if use_json else "cannot write to stdout"
    return f"{what}: {output_error(err, 'stdout').strerror}"


@contextlib.contextmanager
def sigterm_raises() -> Iterator[None]:
    """While a command runs, SIGTERM raises Terminated and starts the watchdog's grace
    period. Signal handlers belong to the main thread; elsewhere nothing changes."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    read, write = os.pipe()
    os.set_blocking(write, False)
    previous_fd = signal.set_wakeup_fd(write, warn_on_full_buffer=False)
    previous = signal.signal(signal.SIGTERM, _terminate)
    threading.Thread(target=_watchdog, args=(read,), name="bulletnav-sigterm", daemon=True).start()
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)
        signal.set_wakeup_fd(previous_fd)
        os.close(write)  # the watchdog reads EOF and returns


def _terminate(signum, frame) -> None:
    signal.signal(signal.SIGTERM, signal.SIG_DFL)  # a second SIGTERM ends the process outright
    raise Terminated()


def _watchdog(read: int) -> None:
    """Wait for SIGTERM's byte (written by the C handler, whatever the main thread does);
    then give the clean-up TERM_GRACE seconds before ending the process."""
    with os.fdopen(read, "rb", buffering=0) as pipe:
        while byte := pipe.read(1):
            if byte[0] == signal.SIGTERM:
                break
        else:
            return  # the command ended
        done = threading.Event()
        done.wait(TERM_GRACE)
        with contextlib.suppress(OSError):
            os.write(2, b"bulletnav: terminated (stuck; ended without clean-up)\n")
        os._exit(EXIT_TERMINATED)
