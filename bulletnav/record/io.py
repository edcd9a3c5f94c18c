"""Recording files, written whole or not at all.

The stream is encoded in memory (rerun's binary stream, flushed with a timeout) and the
bytes are written by fileio.atomic_write_bytes: a temporary file with a short name in
the target's folder, fsync, rename. rerun's own file sink is not used: on a full disk
its writer thread dies ("File-writer thread shut down prematurely") and a flush
without a timeout can then wait for it forever inside rerun's C code, where no Python
signal handler runs (issue 25: `run --record` on a full disk ignored SIGTERM).

Same episode, same content, but not the same bytes: the stream is made with a fixed
recording id and without rerun's default properties (their start time is the wall
clock), yet rerun 0.41 stamps every row and chunk with a time-based id (TUID) and
gives the embedded blueprint a random store id, and its SDK offers no way to set
either. Two recordings of one episode are equal by `rerun rrd compare`, not by cmp
(tests/record/test_record_determinism.py; README "Recordings").
"""
from __future__ import annotations

from pathlib import Path

import rerun as rr

from bulletnav.fileio import atomic_write_bytes, check_output_file

APPLICATION_ID = "bulletnav"
FLUSH_TIMEOUT = 120.0  # [s] encoding what was logged: seconds at most; past this rerun is stuck
MIN_FREE_BYTES = 200_000  # [bytes] the smallest recording is larger (a one-step point episode: 244,677)


def check_rrd_path(path: str | Path) -> Path:
    """A .rrd path that can be written now: fileio.check_output_file, with MIN_FREE_BYTES
    free (ValueError otherwise; the CLI turns it into a UserError)."""
    path = Path(path)
    if path.suffix != ".rrd":
        raise ValueError(f"{path}: a recording file must end in .rrd")
    try:
        return check_output_file(path, MIN_FREE_BYTES)
    except OSError as err:
        raise ValueError(str(err)) from None


def encode(rec_id: str, blueprint, send) -> bytes:
    """The .rrd bytes of a fresh stream of its own (never the global one) with `blueprint`
    as its default, after send(rec)."""
    rec = rr.RecordingStream(APPLICATION_ID, recording_id=rec_id, send_properties=False)  # no start time
    stream = rr.binary_stream(rec)
    try:
        rec.send_blueprint(blueprint, make_active=False, make_default=True)
        send(rec)
        data = stream.read(flush=True, flush_timeout_sec=FLUSH_TIMEOUT) or b""
    finally:
        rec.disconnect()
    return data + (stream.read(flush=False) or b"")


def write_atomically(path: Path, rec_id: str, blueprint, send) -> Path:
    """Encode the stream and write it to `path` only if it all worked."""
    atomic_write_bytes(path, encode(rec_id, blueprint, send))
    return path
