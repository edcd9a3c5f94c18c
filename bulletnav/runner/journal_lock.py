"""One bulletnav process per results journal at a time (issue 25).

A campaign holds an exclusive `fcntl.flock` (LOCK_EX | LOCK_NB) on a sibling lock
file, `.NAME.lock` (a hashed short name for a long NAME) beside the journal's real path, from before the journal is read
until after its final rewrite; a second process on the same journal is refused at
once (UserError: "F: in use by another bulletnav process (pid N)"), never made to
wait. The lock is on a sibling because the final rewrite replaces the journal's
inode (temporary file, then rename). The lock file holds the holder's pid and is
removed by it on release; a process killed outright leaves it behind, harmless:
the kernel dropped its lock, and the next campaign takes the file over.

Claims nest within a process (the CLI claims when it checks --results, before
PyBullet starts; run_campaign claims again): the lock is dropped when the last
claim is released, or by release_all() when a command ends.
"""
from __future__ import annotations

import contextlib
import fcntl
import hashlib
import os
from collections.abc import Iterator
from pathlib import Path

from bulletnav.errors import UserError

MAX_LOCK_NAME = 255  # [bytes] a file name on Linux file systems
_HELD: dict[Path, list[int]] = {}  # lock file -> [its descriptor, claims]


def lock_path(journal: str | Path) -> Path:
    """The lock file of a journal: beside its real path, so that two names of one file share it;
    `.NAME.lock`, or for a name too long for that, `.bn-<16 hex of its sha256>.lock`."""
    real = Path(journal).resolve()
    name = f".{real.name}.lock"
    if len(os.fsencode(name)) > MAX_LOCK_NAME:
        name = f".bn-{hashlib.sha256(os.fsencode(real.name)).hexdigest()[:16]}.lock"
    return real.with_name(name)


@contextlib.contextmanager
def locked(journal: str | Path | None) -> Iterator[None]:
    """Hold the journal's lock for the block (nothing when journal is None)."""
    if journal is None:
        yield
        return
    claim(journal)
    try:
        yield
    finally:
        release(journal)


def claim(journal: str | Path) -> None:
    """Take the journal's lock (or one more claim on it); UserError when another process holds it."""
    lock = lock_path(journal)
    if lock in _HELD:
        _HELD[lock][1] += 1
    else:
        _HELD[lock] = [_acquire(lock, journal), 1]


def release(journal: str | Path) -> None:
    held = _HELD.get(lock_path(journal))
    if held is not None:
        held[1] -= 1
        if held[1] <= 0:
            _drop(lock_path(journal))


def release_all() -> None:
    """Drop every lock this process holds (the end of a command)."""
    for lock in list(_HELD):
        _drop(lock)


def _drop(lock: Path) -> None:
    fd, _ = _HELD.pop(lock)
    with contextlib.suppress(FileNotFoundError):
        os.unlink(lock)  # while still locked: who opened it meanwhile sees it is gone (_acquire)
    fcntl.flock(fd, fcntl.LOCK_UN)  # now, even if a child process holds a copy of fd
    os.close(fd)


def _acquire(lock: Path, journal: str | Path) -> int:
    """The descriptor of the locked lock file, with this process's pid in it."""
    while True:
        try:
            fd = os.open(lock, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o644)
        except OSError as err:
            raise UserError(f"{journal}: cannot make its lock file {lock}: {err.strerror}") from None
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            pid = _holder(fd)
            os.close(fd)
            raise UserError(f"{journal}: in use by another bulletnav process (pid {pid})") from None
        if _same_file(fd, lock):
            os.ftruncate(fd, 0)
            os.write(fd, f"{os.getpid()}\n".encode())
            return fd
        os.close(fd)  # its holder removed it as we opened it: take the new one


def _holder(fd: int) -> str:
    text = os.pread(fd, 32, 0).decode("ascii", "replace").strip()
    return text if text.isdigit() else "unknown"


def _same_file(fd: int, lock: Path) -> bool:
    try:
        st = os.stat(lock)
    except FileNotFoundError:
        return False
    mine = os.fstat(fd)
    return (st.st_dev, st.st_ino) == (mine.st_dev, mine.st_ino)
