"""Issue 25, results journals on a hostile tester's fresh clone: rows of other jobs are
kept, a second process on a journal is refused at once, a resumed eval gives the
uninterrupted document with and without --record-dir (and records when asked), seeds
take 64 bits in every command and stay readable, and a garbage journal is refused at
its first bad line for a line's memory, not the file's."""
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from reliability_helpers import BULLETNAV, WORLD, cli, one_error_line

from bulletnav.cli import build_parser
from bulletnav.core.params import MAX_SEED
from bulletnav.core.world.loader import load_world
from bulletnav.errors import UserError
from bulletnav.resources import worlds_dir
from bulletnav.runner import journal, journal_lock
from bulletnav.runner.campaign import run_campaign
from bulletnav.runner.jobs import jobs_for
from bulletnav.runner.options import EpisodeOptions

FAST = ["--navigator", "teacher", "--robot", "point", "--sonar", "ideal", "--dynamics", "kinematic",
        "--workers", "1", "--no-progress", "--json"]
TASKS = ("duo-task00.rrd", "duo-task01.rrd")


def _eval(capfd, world, *extra) -> tuple[int, str, str]:
    code = cli(["eval", world, *FAST, *extra])
    out, err = capfd.readouterr()
    return code, out, err


def _keys(path: Path) -> list[str]:
    return [row["key"] for row in journal.read_journal(path).rows]


def _cut(path: Path, rows: int) -> None:
    """What a campaign killed after `rows` finished runs leaves: the header and those rows."""
    lines = path.read_text().splitlines(keepends=True)
    path.write_text("".join(lines[:1 + rows]))


def test_rows_of_another_world_and_other_options_are_kept(world, tmp_path, capfd):
    other = tmp_path / "duo2.toml"
    other.write_text(WORLD.replace('name = "duo"', 'name = "duo2"'))
    results = tmp_path / "r.jsonl"
    code, first, _ = _eval(capfd, world, "--results", results)
    duo = _keys(results)
    assert code == 0 and _eval(capfd, other, "--results", results)[0] == 0
    assert _eval(capfd, world, "--seed", "1", "--results", results)[0] == 0
    kept = _keys(results)
    assert len(kept) == len(set(kept)) == 6 and kept[:2] == duo and kept[2].startswith("duo2/0/")
    code, again, err = _eval(capfd, world, "--results", results)
    assert code == 0 and again == first and "resumed 2 of 2 runs" in err
    assert sorted(_keys(results)) == sorted(kept)  # a campaign that ran nothing drops nothing
    assert not journal_lock.lock_path(results).exists()  # released when the command ended


@pytest.fixture()
def holder(tmp_path):
    """Another process holding the lock of results.jsonl (the lab's journal name in its
    --out folder) by journal_lock.claim, until the test ends."""
    results = tmp_path / "results.jsonl"
    code = f"from bulletnav.runner import journal_lock; journal_lock.claim({str(results)!r}); " \
           "print('held', flush=True); import sys; sys.stdin.read()"
    proc = subprocess.Popen([sys.executable, "-c", code], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                            text=True, env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)})
    assert proc.stdout is not None and proc.stdout.readline() == "held\n"  # waits on the event
    yield results, proc.pid
    proc.communicate("")


def test_a_second_process_on_a_journal_is_refused_at_once(world, holder, capfd):
    results, pid = holder
    results.write_text(journal.HEADER_LINE + "\n")
    code, out, err = _eval(capfd, world, "--results", results)
    assert code == 2 and out == ""
    assert one_error_line(err) == f"bulletnav: error: --results {results}: in use by another " \
                                   f"bulletnav process (pid {pid})"
    assert results.read_text() == journal.HEADER_LINE + "\n"


def _wait_for_lock(results: Path, proc: subprocess.Popen) -> None:
    """Until proc holds the journal's lock (its pid in the lock file): an event, polled."""
    lock, deadline = journal_lock.lock_path(results), time.monotonic() + 300
    while time.monotonic() < deadline and proc.poll() is None:
        if lock.exists() and lock.read_text().strip() == str(proc.pid):
            return
        time.sleep(0.05)
    raise AssertionError(f"{proc.pid} never held {lock} (exit {proc.poll()})")


def test_two_evals_on_one_journal_the_second_is_refused(tmp_path):
    """The issue's case with two real `bulletnav eval` processes; the first is a long
    campaign (the 7 lab worlds, one run at a time), stopped once the second is refused."""
    results = tmp_path / "r.jsonl"
    argv = [BULLETNAV, "eval", *sorted(str(p) for p in worlds_dir().glob("lab-*.toml")), "--workers", "1",
            "--batch", "off", "--no-progress", "--json", "--results", str(results)]
    first = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        _wait_for_lock(results, first)
        second = subprocess.run(argv, capture_output=True, text=True, timeout=300)
        assert first.poll() is None, "the first campaign ended before the second started"
    finally:
        first.send_signal(signal.SIGTERM)
        _, first_err = first.communicate(timeout=300)
    assert second.returncode == 2 and second.stdout == ""
    assert one_error_line(second.stderr) == f"bulletnav: error: --results {results}: in use by another " \
                                            f"bulletnav process (pid {first.pid})"
    assert first.returncode == 143, first_err
    assert not results.exists() or journal.read_journal(results)  # the first's journal whole, if begun
    assert not journal_lock.lock_path(results).exists()


def test_lab_and_the_campaign_api_refuse_a_held_journal_too(world, holder, capfd):
    results, pid = holder
    assert cli(["lab", "--out", results.parent, "--no-progress"]) == 2
    assert f"in use by another bulletnav process (pid {pid})" in one_error_line(capfd.readouterr().err)
    jobs = jobs_for([load_world(world)], EpisodeOptions(navigator="teacher", robot="point", sonar="ideal"))
    with pytest.raises(UserError, match=f"pid {pid}"):
        run_campaign(jobs, workers=1, results=results, progress=False)
    assert not results.exists()


def test_a_resumed_eval_gives_the_uninterrupted_document_and_records(world, tmp_path, capfd):
    plain, recorded = tmp_path / "plain.jsonl", tmp_path / "recorded.jsonl"
    code, whole, _ = _eval(capfd, world, "--results", plain)
    assert code == 0 and _eval(capfd, world, "--results", recorded, "--record-dir", tmp_path / "a")[1] == whole
    _cut(recorded, 1)  # a recorded row (its path in it) resumed without --record-dir
    code, out, err = _eval(capfd, world, "--results", recorded)
    assert code == 0 and out == whole and "resumed 1 of 2" in err
    _cut(plain, 1)  # an unrecorded row resumed with --record-dir: run again, and recorded
    code, out, err = _eval(capfd, world, "--results", plain, "--record-dir", tmp_path / "b")
    assert code == 0 and out == whole and "bulletnav: resumed" not in err
    assert sorted(p.name for p in (tmp_path / "b").iterdir()) == ["campaign.rrd", *TASKS]
    _cut(plain, 1)  # a recorded row whose recording is there: taken
    code, out, err = _eval(capfd, world, "--results", plain, "--record-dir", tmp_path / "b")
    assert code == 0 and out == whole and "resumed 1 of 2" in err


def _seed_commands(parser=None, prefix=()) -> list[tuple[str, ...]]:
    """Every (sub)command that takes --seed, as its argv prefix."""
    parser = parser or build_parser()
    found = [prefix] if "--seed" in parser._option_string_actions else []
    for action in parser._subparsers._group_actions if parser._subparsers else []:
        for name, sub in getattr(action, "choices", {}).items():
            found += _seed_commands(sub, (*prefix, name))
    return found


def test_every_command_refuses_a_seed_beyond_64_bits_naming_the_range(capfd):
    commands = _seed_commands()
    assert ("eval",) in commands and ("world", "random") in commands and len(commands) >= 8
    for argv in commands:
        assert cli([*argv, "--seed", str(MAX_SEED + 1)]) == 2, argv
        line = one_error_line(capfd.readouterr().err)
        assert "--seed" in line and f"[0, {MAX_SEED}]" in line, (argv, line)


def test_the_largest_seed_resumes_from_its_own_journal(world, tmp_path, capfd):
    results = tmp_path / "j.jsonl"
    code, first, _ = _eval(capfd, world, "--seed", str(MAX_SEED), "--results", results)
    assert code == 0 and json.loads(first)["episodes"][0]["seed"] == MAX_SEED
    code, again, err = _eval(capfd, world, "--seed", str(MAX_SEED), "--results", results)
    assert code == 0 and again == first and "resumed 2 of 2" in err
    assert _eval(capfd, world, "--seed", str(MAX_SEED), "--results", results, "--fresh")[1] == first


PEAK = """import resource, sys
from bulletnav.errors import UserError
from bulletnav.resources import worlds_dir
from bulletnav.runner.journal import read_journal
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
try:
    read_journal(sys.argv[1])
except UserError as err:
    print(err)
print((resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before) * 1024)
"""


@pytest.mark.parametrize("kind", ["random", "no_newline", "after_two_good_lines"])
def test_a_100_mb_garbage_journal_is_refused_for_a_lines_memory(world, tmp_path, capfd, kind):
    head, good = b"", tmp_path / "good.jsonl"
    if kind == "after_two_good_lines":  # the header and a finished row
        assert _eval(capfd, world, "--results", good)[0] == 0
        head = b"".join(good.read_bytes().splitlines(keepends=True)[:2])
    garbage = tmp_path / "garbage.jsonl"
    garbage.write_bytes(head + (b"a" * 100_000_000 if kind == "no_newline" else os.urandom(100_000_000)))
    done = subprocess.run([sys.executable, "-c", PEAK, garbage], capture_output=True, text=True, check=True,
                          env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)})
    message, grown = done.stdout.splitlines()
    line = {"random": "not a bulletnav results journal", "no_newline": ":1: a line longer than 16 MiB",
            "after_two_good_lines": ":3: damaged results row"}[kind]
    assert message.startswith(str(garbage)) and line in message, message
    assert int(grown) < 2 * journal.MAX_LINE_BYTES + (8 << 20)  # bytes: a line, never the file


def test_a_journal_over_the_total_budget_is_refused_by_its_size(world, tmp_path, capfd, monkeypatch):
    results = tmp_path / "big.jsonl"
    results.write_bytes(journal.HEADER_LINE.encode() + b"\n" + b"x" * 200)
    monkeypatch.setattr(journal, "MAX_BYTES", 100)  # stands for 256 MiB: its size refuses it
    code, out, err = _eval(capfd, world, "--results", results)
    assert code == 2 and out == "" and f"--results {results}: larger than 0 MiB" in one_error_line(err)
