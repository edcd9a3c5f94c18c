"""--scheduler ADDRESS: the campaign on a dask.distributed LocalCluster (loopback) gives
exactly the rows of the local process pool; a missing dask or an unreachable scheduler
is one line and exit 2, with no results file written."""
import json
import sys

import pytest
from reliability_helpers import POINT_TEACHER, cli, one_error_line

from bulletnav.core.world.model import Box, Task, World
from bulletnav.runner import dask_backend
from bulletnav.runner.campaign import run_campaign
from bulletnav.runner.jobs import jobs_for
from bulletnav.runner.options import EpisodeOptions
from patience import DASK_PATIENT, HUNG

distributed = pytest.importorskip("distributed")

TRIO = World("trio", (4.0, 3.0), boxes=(Box((2.0, 1.5), (0.4, 0.8, 0.6)),),
             tasks=(Task((0.5, 1.5, 0.0), (3.5, 1.6)), Task((0.5, 0.6, 0.0), (3.5, 2.4)),
                    Task((0.6, 2.5, 0.0), (3.4, 0.5))))


@pytest.fixture(autouse=True)
def patient_connect(monkeypatch):
    """The clusters here are on this host: a slow connection is a loaded host, not a lost
    network, so the default --connect-timeout (5 s) is HUNG (the tests of the timeout set 1 s)."""
    monkeypatch.setattr(dask_backend, "CONNECT_TIMEOUT", HUNG)


@pytest.fixture(scope="module")
def scheduler():
    """One light in-process worker thread on 127.0.0.1 over TCP (HTTP on a free port)."""
    cluster = distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                       dashboard_address=":0", protocol="tcp", host="127.0.0.1")
    yield cluster.scheduler_address
    cluster.close()


def test_dask_rows_equal_the_local_pool(scheduler):
    jobs = jobs_for([TRIO], EpisodeOptions(navigator="context", robot="point", sonar="realistic",
                                           seed=3, max_steps=40))
    local = run_campaign(jobs, workers=2, progress=False)
    remote = run_campaign(jobs, progress=False, scheduler=scheduler)
    assert [r["task"] for r in remote] == [0, 1, 2]
    assert all(r["outcome"] != "error" for r in remote), remote
    assert json.dumps(remote, sort_keys=True) == json.dumps(local, sort_keys=True)


def test_eval_scheduler_json_and_resume_match_local(scheduler, world, tmp_path, capfd):
    args = ["eval", world, *POINT_TEACHER, "--seed", "5", "--no-progress", "--json"]
    assert cli(args + ["--workers", "1"]) == 0
    local = capfd.readouterr().out
    results = tmp_path / "r.jsonl"
    assert cli(args + ["--scheduler", scheduler, "--results", results]) == 0
    remote = capfd.readouterr().out
    assert remote == local and json.loads(remote)["runs"] == 2
    lines = results.read_text().splitlines()
    results.write_text("\n".join(lines[:2]) + "\n")  # header and first row: as if interrupted
    assert cli(args + ["--scheduler", scheduler, "--results", results]) == 0
    assert capfd.readouterr().out == local
    assert results.read_text().splitlines() == lines


def test_missing_dask_is_one_line_exit_2(world, tmp_path, monkeypatch, capfd):
    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed -> ImportError
    results = tmp_path / "r.jsonl"
    code = cli(["eval", world, *POINT_TEACHER, "--scheduler", "tcp://127.0.0.1:9",
                "--results", results, "--no-progress", "--json"])
    out, err = capfd.readouterr()
    assert code == 2 and out == ""
    assert "--scheduler" in one_error_line(err) and "not installed" in err
    assert not results.exists()


@pytest.mark.parametrize("command", ["paper", "study"])
def test_unreachable_scheduler_is_one_line_exit_2(command, tmp_path, monkeypatch, capfd):
    """--scheduler reaches the campaign from paper and study too: the connection is tried
    before the results file is opened."""
    monkeypatch.setattr(dask_backend, "CONNECT_TIMEOUT", 1.0)
    if command == "paper":
        results = tmp_path / "r.jsonl"
        argv = ["paper", "--table", "2", "--quick", "--results", results]
    else:
        results = tmp_path / "s" / "results.jsonl"
        argv = ["study", "surfaces", "--quick", "--out", tmp_path / "s"]
    code = cli([*argv, "--scheduler", "tcp://127.0.0.1:9", "--no-progress", "--json"])
    out, err = capfd.readouterr()
    assert code == 2 and out == ""
    assert "--scheduler tcp://127.0.0.1:9" in one_error_line(err)
    assert not results.exists()


def test_scheduler_without_workers_is_one_line_exit_2(world, tmp_path, monkeypatch, capfd):
    monkeypatch.setattr(dask_backend, "CONNECT_TIMEOUT", 1.0)
    with distributed.LocalCluster(n_workers=0, processes=False, dashboard_address=":0",
                                  protocol="tcp", host="127.0.0.1") as empty:
        results = tmp_path / "r.jsonl"
        code = cli(["eval", world, *POINT_TEACHER, "--scheduler", empty.scheduler_address,
                    "--results", results, "--no-progress", "--json"])
    out, err = capfd.readouterr()
    assert code == 2 and out == "" and "no dask worker" in one_error_line(err)
    assert not results.exists()


@pytest.mark.slow
@pytest.mark.parametrize("argv", [["paper", "--table", "2", "--quick"],
                                  ["study", "surfaces", "--quick"]])
def test_paper_and_study_on_dask_equal_local(argv, scheduler, tmp_path, capfd):
    """The full-size check of the same (about a minute each on 2 busy cores)."""
    outs = []
    for extra in (["--workers", "2"], ["--scheduler", scheduler]):
        out = ["--out", tmp_path / extra[0]] if argv[0] == "study" else []
        assert cli([*argv, *extra, *out, "--no-progress", "--json"]) == 0
        outs.append(capfd.readouterr().out)
    assert outs[0] == outs[1]


def killing_job(job):
    """Kill the dask worker process running task 1 (SIGKILL: no exception, no result)."""
    import os
    import signal

    from bulletnav.runner.jobs import run_job
    if job.task == 1:
        os.kill(os.getpid(), signal.SIGKILL)
    return run_job(job)


@pytest.mark.timing
def test_dead_dask_worker_is_an_error_row_others_kept(monkeypatch):
    """With allowed-failures 0 dask gives up on the first death (KilledWorker) and blames
    every job on that worker; re-run alone, only the killer dies again: its row is 'worker
    process died' with world, task and seed, the others are the local pool's rows."""
    import dask
    jobs = jobs_for([TRIO], EpisodeOptions(navigator="teacher", robot="point", sonar="ideal", seed=2))
    with dask.config.set({**DASK_PATIENT, "distributed.scheduler.allowed-failures": 0}), \
            distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                                     dashboard_address=":0", protocol="tcp", host="127.0.0.1") as cl:
            rows = run_campaign(jobs, progress=False, scheduler=cl.scheduler_address, fn=killing_job)
    assert rows[1] == {"world": "trio", "task": 1, "seed": 2, "outcome": "error",
                       "error": "worker process died"}
    local = run_campaign(jobs, workers=1, progress=False)
    assert [rows[0], rows[2]] == [local[0], local[2]]
