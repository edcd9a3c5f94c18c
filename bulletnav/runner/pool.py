"""The local process pool that runs a campaign's jobs (campaign.run_campaign).

A job whose worker process dies (segfault, os._exit, OOM kill) breaks the
pool: the jobs that were running then are re-run one by one in a pool of
their own, so only the one that kills its worker again is lost (an error row
"worker process died"), and the rest go on in a fresh pool.

Workers die with their campaign. Each holds the read end of a pipe whose
write end only the parent has: when the parent ends, however it ends
(SIGKILL, SIGTERM, Ctrl-C, a crash), a thread in every worker reads EOF,
removes the campaign's temporary folder (a killed parent cannot) and exits at
once; the forkserver and the resource tracker then exit as their last
clients go. An interrupted parent closes its end itself instead of letting
the pool's shutdown wait for the queued jobs. The temporary folder is
flock-ed by its parent while it runs, so a later campaign removes any folder
whose lock is free (a parent killed while no worker ran).
"""
from __future__ import annotations

import contextlib
import fcntl
import glob
import multiprocessing as mp
import os
import re
import shutil
import signal
import stat
import tempfile
import threading
import time
from collections.abc import Callable, Iterator
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from multiprocessing import util as mp_util
from multiprocessing.connection import Connection
from pathlib import Path

from bulletnav.runner.jobs import Job, error_row

# ---- the worker side ---------------------------------------------------------------

_MARKERS = ""  # folder where a worker notes the job it is running (set per worker)


def _init_worker(markers: str, watch: Connection, parent_tmp: str) -> None:
    """One thread per worker (2 workers on 2 cores must not fight over BLAS threads);
    Ctrl-C is the parent's to handle (it stops the workers through the pipe); temporary
    files go inside the campaign's folder, which goes whatever happens."""
    global _MARKERS
    _MARKERS = markers
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    tmp = os.path.join(markers, "tmp")
    os.makedirs(tmp, exist_ok=True)
    tempfile.tempdir = os.environ["TMPDIR"] = tmp
    threading.Thread(target=_watch, args=(watch, markers, parent_tmp), daemon=True).start()
    for var in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
        os.environ[var] = "1"


def _watch(watch: Connection, markers: str, parent_tmp: str) -> None:
    """Wait for EOF on the pipe: the parent ended, or stopped the workers. If its lock on
    the folder comes free, it is gone: remove what it left behind. Then exit at once."""
    with contextlib.suppress(EOFError, OSError):
        watch.recv_bytes()
    if _owner_gone(markers):
        for path in (markers, parent_tmp):
            shutil.rmtree(path, ignore_errors=True)
    os._exit(1)


def _owner_gone(folder: str, tries: int = 5, pause: float = 0.1) -> bool:
    """The lock of a dead process is freed as its pipe closes (give it 0.5 s); a parent
    that stopped the workers itself still holds it, and cleans up itself."""
    for _ in range(tries):
        if _abandoned(folder):
            return True
        time.sleep(pause)
    return False


def _marked(fn: Callable[[Job], dict], job: Job) -> dict:
    """Call fn(job) with a marker file naming the job while it runs."""
    marker = Path(_MARKERS) / f"{os.getpid()}.job" if _MARKERS else None
    if marker:
        marker.write_text(job.key)
    row = fn(job)
    if marker:
        marker.unlink()
    return row


# ---- the parent side ---------------------------------------------------------------

PREFIX = "bulletnav-campaign-"  # in the system temp folder
_LOCKED = PREFIX + "run-"  # folders made since the lock (older ones: PREFIX + 8 characters)
_STAGING = ".bulletnav-staging-"
_OLD_AGE = 86400.0  # [s] an unlocked old-style folder untouched this long is abandoned


@dataclass(frozen=True)
class Scratch:
    """What a campaign's workers share with it: the markers folder and the watchdog pipe."""
    folder: str
    watch: Connection  # read end, passed to every worker
    alive: Connection  # write end, only the parent holds it: closed, every worker exits


@contextlib.contextmanager
def scratch() -> Iterator[Scratch]:
    """A locked temporary folder and the watchdog pipe, for one campaign."""
    sweep(tempfile.gettempdir())
    lock, folder = _locked_folder()
    watch, alive = mp.Pipe(duplex=False)
    try:
        yield Scratch(folder, watch, alive)
    finally:
        alive.close()
        watch.close()
        shutil.rmtree(folder, ignore_errors=True)
        os.close(lock)


def _locked_folder() -> tuple[int, str]:
    """A new folder, flock-ed by this process (the lock ends with the process); made under
    a staging name first, so that no sweep ever sees it unlocked."""
    staging = tempfile.mkdtemp(prefix=_STAGING)
    lock = os.open(staging, os.O_RDONLY)
    fcntl.flock(lock, fcntl.LOCK_EX)
    folder = os.path.join(os.path.dirname(staging), _LOCKED + os.path.basename(staging)[len(_STAGING):])
    os.rename(staging, folder)
    return lock, folder


def sweep(tmp: str) -> None:
    """Remove the temporary folders of campaigns that ended without removing them: only
    folders this code makes (a mkdtemp name of ours, a real folder owned by this user,
    not a link), never a user's folder that merely starts with PREFIX."""
    for path in glob.glob(os.path.join(glob.escape(tmp), PREFIX + "*")):
        if _made_here(path) and _abandoned(path):
            shutil.rmtree(path, ignore_errors=True)


_OUR_NAME = re.compile(re.escape(PREFIX) + r"(run-)?[a-z0-9_]{8}")  # tempfile.mkdtemp's 8 characters


def _made_here(path: str) -> bool:
    if not _OUR_NAME.fullmatch(os.path.basename(path)):
        return False
    try:
        st = os.lstat(path)
    except OSError:
        return False
    return stat.S_ISDIR(st.st_mode) and st.st_uid == os.getuid()


def _abandoned(path: str) -> bool:
    """Its lock is free (the campaign ended); an old-style folder: untouched for a day."""
    if not os.path.basename(path).startswith(_LOCKED):
        with contextlib.suppress(OSError):
            return time.time() - os.stat(path).st_mtime > _OLD_AGE
        return False
    try:
        fd = os.open(path, os.O_RDONLY)
    except OSError:
        return False
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        return True
    except OSError:  # held: its campaign runs
        return False
    finally:
        os.close(fd)


def _context():
    methods = mp.get_all_start_methods()
    return mp.get_context("forkserver" if "forkserver" in methods else "spawn")


def _pool(workers: int, shared: Scratch) -> ProcessPoolExecutor:
    parent_tmp = mp_util.get_temp_dir()  # the forkserver's socket: left if we are killed
    return ProcessPoolExecutor(max_workers=workers, mp_context=_context(), initializer=_init_worker,
                               initargs=(shared.folder, shared.watch, parent_tmp))


def _running(markers: str) -> set[str]:
    """Keys of the jobs that were running when the pool broke (their markers stayed)."""
    keys = set()
    for f in Path(markers).glob("*.job"):
        keys.add(f.read_text())
        f.unlink()
    return keys


def execute(jobs: list[Job], workers: int, fn) -> Iterator[tuple[Job, dict]]:
    """Yield (job, row) as jobs finish; isolate the jobs that kill their worker."""
    suspects: list[Job]
    queue, suspects = list(jobs), []
    with scratch() as shared:
        while queue or suspects:
            if suspects:  # one at a time, alone in a pool: a second death is theirs
                job = suspects.pop(0)
                yield from _batch([job], 1, fn, shared, queue, [], dead_is_error=True)
                continue
            batch, queue = queue, []
            yield from _batch(batch, min(workers, len(batch)), fn, shared, queue, suspects)


def _batch(batch, workers, fn, shared: Scratch, requeue, suspects, dead_is_error=False):
    broken: list[Job] = []
    with _pool(workers, shared) as pool:
        try:
            yield from _collect(pool, batch, fn, broken)
        except BaseException:  # interrupted, or the caller stopped: end the workers now (the
            shared.alive.close()  # pool's shutdown would wait for every queued job)
            raise
    if not broken:
        return
    if dead_is_error:
        for job in broken:
            yield job, error_row(job, "worker process died")
        return
    running = _running(shared.folder) & {job.key for job in broken}
    if not running:  # died before noting its job (e.g. at start-up): suspect them all
        running = {job.key for job in broken}
    for job in broken:  # jobs that were running are suspects; queued ones simply go again
        (suspects if job.key in running else requeue).append(job)


def _collect(pool, batch, fn, broken: list[Job]) -> Iterator[tuple[Job, dict]]:
    """(job, row) as the pool's jobs finish; the jobs lost with a dead worker go to broken."""
    futures = {pool.submit(_marked, fn, job): job for job in batch}
    for fut in as_completed(futures):
        job = futures[fut]
        try:
            yield job, fut.result()
        except BrokenProcessPool:
            broken.append(job)
        except Exception as err:  # e.g. a job that cannot be pickled
            yield job, error_row(job, f"{type(err).__name__}: {err}")
