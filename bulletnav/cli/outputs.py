"""Where every command's outputs are checked: before any work starts, each output file or
folder a command names is checked here (fileio.check_output_file / check_output_folder:
a regular file or a new name, a name the file system takes, a folder a temporary file
can be made in), and the option that named it is remembered, so that a write the OS
refuses later (a full disk) is one line naming that option and the path. The writes
themselves are fileio.atomic_write_bytes: nothing half-written.
"""
from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path

from bulletnav.errors import UserError
from bulletnav.fileio import (
    OutputFileError,
    check_output_file,
    check_output_folder,
    free_bytes,
    output_error,
    plot_format,
)


def writable_path(path: str | Path, option: str, size: int = 1) -> Path:
    """Check an output file's path before any work (fileio.check_output_file: a new name or
    a regular file, a name the file system takes, a folder a temporary file can be made
    in, `size` bytes free); UserError otherwise. Later write errors name `option`."""
    p = Path(path)
    try:
        check_output_file(p, size)
    except OutputFileError as err:
        raise UserError(f"{option} {err}") from None
    _OPTIONS[_key(p)] = option
    return p


def writable_folder(path: str | Path, option: str) -> Path:
    """An existing output folder that files can be made in (probed); later write errors of
    the files in it name `option`."""
    p = Path(path)
    try:
        check_output_folder(p)
    except OutputFileError as err:
        raise UserError(f"{option} {err}") from None
    _OPTIONS[_key(p)] = option
    return p


RUN_BYTES = 4096  # [bytes] room per run of a campaign: a run's row is about 0.9 KB (measured on
# the lab), written in the journal, in the summary and, by lab, in runs/


def recording_room(runs: int) -> int:
    """Room for the recordings of `runs` episodes (record/io.py MIN_FREE_BYTES each)."""
    from bulletnav.record.io import MIN_FREE_BYTES
    return runs * MIN_FREE_BYTES


_OPTIONS: dict[str, str] = {}  # output path or folder -> the option that named it


def forget_outputs() -> None:
    """A new command: no option names any path yet (commands can run in one process)."""
    _OPTIONS.clear()


def _key(path: Path) -> str:
    return os.path.abspath(path)


def output_failure(err: OSError) -> str:
    """One line for an output the OS refused: the option that named it (or its folder), the
    path, why, and that nothing was written."""
    if not err.filename:  # a write that names no file (a library's)
        return f"a write failed: {output_error(err, '').strerror}"
    path = str(err.filename)
    probe, option = _key(Path(path)), ""
    while probe and not option:
        option = _OPTIONS.get(probe, "")
        probe = "" if os.path.dirname(probe) == probe else os.path.dirname(probe)
    reason = output_error(err, path).strerror
    whole = " (nothing written)" if isinstance(err, OutputFileError) else ""  # an atomic write's
    return f"{option + ' ' if option else 'cannot write '}{path}: {reason}{whole}"


def plot_path(path: str | Path, option: str) -> tuple[Path, str]:
    """A figure file to write and its format, from its extension (png, svg, pdf); any
    other extension is a UserError before anything runs."""
    p = writable_path(path, option)
    try:
        return p, plot_format(p)
    except ValueError as err:
        raise UserError(f"{option} {p}: {err}") from None


def planned_dir(text: str, option: str, files: Iterable[str] = (), folders: Iterable[str] = (),
                room: int = 0) -> Path:
    """An output folder that output_dir will make once the work starts: a UserError now
    if it could not be, or files could not be made in it (probed in its nearest existing
    folder), so that bad input leaves no empty folder behind. `files` and `folders`: the
    fixed names the command writes in it, each checked now if it already exists (a device
    or a folder where a file goes is refused before the work, not after it). `room`: the
    bytes the command will write there at least (a full disk is refused now)."""
    p = probe = Path(text)
    while not (probe.exists() or probe.is_symlink()) and probe != probe.parent:
        probe = probe.parent
    if not probe.is_dir():
        raise UserError(f"{option} {text}: cannot create the folder ({probe} is not a folder)")
    writable_folder(probe, option)
    if room and free_bytes(probe) < room:
        raise UserError(f"{option} {text}: no space left on the device ({free_bytes(probe):,} bytes "
                        f"free, the work writes at least {room:,})")
    if p.is_dir():
        _check_names(p, option, files, folders)
    return p


def _check_names(folder: Path, option: str, files: Iterable[str], folders: Iterable[str]) -> None:
    for name in folders:
        sub = folder / name
        if (sub.exists() or sub.is_symlink()) and not sub.is_dir():
            raise UserError(f"{option} {sub}: exists and is not a folder")
    for name in files:
        if (folder / name).exists() or (folder / name).is_symlink():
            writable_path(folder / name, option)


def output_dir(text: str, option: str) -> Path:
    """Create an output folder; UserError when it cannot be, or files cannot be made in it."""
    p = Path(text)
    try:
        p.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise UserError(f"{option} {text}: cannot create the folder ({output_error(err, p).strerror})") from None
    return writable_folder(p, option)
