"""A navigator of one's own (`--navigator module:Class`, or an entry point) through the commands."""
import json
import os
import sys
import textwrap

import pytest

from bulletnav.navigators import plugins, registry
from exit_code import cli

MODULE = '''
import math


class Straight:
    """Heads for the goal: the point robot's direction, the tricycle's steering."""
    label = "straight to the goal"

    def __init__(self, robot_kind="point"):
        self.robot_kind, self.resets = robot_kind, 0

    def reset(self, task):
        self.resets += 1

    def decide(self, obs):
        if self.robot_kind == "point":
            return obs.pose.theta + obs.goal_bearing
        return max(-0.7, min(0.7, obs.goal_bearing))


class PointOnly(Straight):
    robots = ("point",)
'''
FAST = ["--dynamics", "kinematic", "--sonar", "ideal", "--no-progress"]


@pytest.fixture
def mymod(tmp_path, monkeypatch):
    """mymod.py in a folder on PYTHONPATH (the workers are new processes: they import it too)."""
    (tmp_path / "mymod.py").write_text(textwrap.dedent(MODULE))
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setenv("PYTHONPATH", f"{tmp_path}:{os.environ.get('PYTHONPATH', '')}")
    _forget()
    yield tmp_path
    _forget()


def _forget():
    """Each test imports its own mymod (the process caches a module and its registration)."""
    sys.modules.pop("mymod", None)
    plugins.load_class.cache_clear()
    registry._EXTERNAL.clear()


def test_eval_suite_runs_your_navigator_in_worker_processes_and_names_it(mymod, tmp_path, capfd):
    suite = tmp_path / "suite"
    assert cli(["suite", "make", "--seed", "1", "--worlds", "1", "--tasks", "2", "--families", "partitions",
                "--out", suite]) == 0
    capfd.readouterr()
    code = cli(["eval", "--suite", suite, "--navigator", "mymod:Straight", "--robot", "point", *FAST,
                "--workers", "2", "--results", tmp_path / "r.jsonl", "--json"])
    out, err = capfd.readouterr()
    assert code == 0, err
    doc = json.loads(out)
    assert doc["options"]["navigator"] == "mymod:Straight" and doc["errors"] == 0
    rows = [json.loads(line) for line in (tmp_path / "r.jsonl").read_text().splitlines() if '"outcome"' in line]
    assert rows and {r["navigator"] for r in rows} == {"mymod:Straight"}


def test_eval_on_a_lab_world_records_your_navigators_runs(mymod, tmp_path, capfd):
    code = cli(["eval", "lab-1-scattered", "--navigator", "mymod:Straight", *FAST, "--workers", "1",
                "--record-dir", tmp_path / "rec", "--json"])
    out, err = capfd.readouterr()
    assert code == 0, err
    doc = json.loads(out)
    assert doc["options"]["navigator"] == "mymod:Straight" and doc["runs"] == 6
    assert len(list((tmp_path / "rec").glob("lab-1-scattered-task*.rrd"))) == 6
    assert "straight to the goal / tricycle" in err  # the table names it by its label


@pytest.mark.slow
def test_the_lab_runs_your_navigator(mymod, tmp_path, capfd):
    code = cli(["lab", "--navigator", "mymod:Straight", "--out", tmp_path / "lab", "--workers", "2",
                "--no-progress", "--json"])
    out, err = capfd.readouterr()
    assert code == 0, err
    assert json.loads(out)["options"]["navigator"] == "mymod:Straight"


@pytest.mark.parametrize("spec, message", [
    ("mymod:Nope", "--navigator mymod:Nope: module 'mymod' has no attribute 'Nope'"),
    ("nosuchmod:X", "--navigator nosuchmod:X: No module named 'nosuchmod'"),
    ("mymod:math", "--navigator mymod:math: math is a module, not a class"),
    ("nosuchname", "--navigator: must be one of context, reactive"),
])
def test_a_bad_navigator_is_one_line_and_exit_2(mymod, spec, message, capfd):
    assert cli(["run", "lab-1-scattered", "--navigator", spec]) == 2
    out, err = capfd.readouterr()
    assert out == "" and err.count("\n") == 1 and message in err


def test_a_navigator_for_the_point_robot_only_is_refused_on_the_lab(mymod, tmp_path, capfd):
    assert cli(["lab", "--navigator", "mymod:PointOnly", "--out", tmp_path / "lab"]) == 2
    assert "drives the point robot only" in capfd.readouterr().err
    assert not (tmp_path / "lab").exists()


def test_an_installed_entry_point_names_a_navigator(mymod, capfd):
    dist = mymod / "mynav-1.0.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: mynav\nVersion: 1.0\n")
    (dist / "entry_points.txt").write_text("[bulletnav.navigators]\nstraight = mymod:Straight\n")
    assert cli(["run", "sim-1-scatter", "--navigator", "straight", "--robot", "point", "--sonar", "ideal",
                "--json"]) in (0, 1)
    run = json.loads(capfd.readouterr().out)
    assert run["navigator"] == "straight" and run["steps"] > 0


def test_the_flow_draws_your_navigators_directions(mymod, tmp_path, capfd):
    code = cli(["flow", "sim-1-scatter", "--goal", "8", "5", "--navigator", "mymod:Straight", "--spacing", "0.5",
                "--out", tmp_path / "flow.png", "--json"])
    out, err = capfd.readouterr()
    assert code == 0, err
    doc = json.loads(out)
    assert doc["navigator"] == "mymod:Straight" and doc["cells"] > 100 and doc["trap_cells"] == 0


def test_an_edited_navigator_is_not_resumed_from_an_old_results_file(mymod, tmp_path, capfd):
    argv = ["eval", "sim-1-scatter", "--navigator", "mymod:Straight", "--robot", "point", *FAST, "--workers", "1",
            "--results", tmp_path / "r.jsonl"]
    assert cli(argv) == 0
    assert cli(argv) == 0 and "resumed 9 of 9" in capfd.readouterr().err
    (mymod / "mymod.py").write_text(textwrap.dedent(MODULE) + "\n# edited\n")
    assert cli(argv) == 0 and "resumed" not in capfd.readouterr().err


def test_a_dask_worker_process_resolves_your_navigator_itself(mymod, capfd):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=":0",
                                  protocol="tcp", host="127.0.0.1") as cluster:
        code = cli(["eval", "sim-1-scatter", "--navigator", "mymod:Straight", "--robot", "point", *FAST,
                    "--scheduler", cluster.scheduler_address, "--json"])
    out, err = capfd.readouterr()
    assert code == 0, err
    doc = json.loads(out)
    assert doc["errors"] == 0 and doc["runs"] == 9 and doc["options"]["navigator"] == "mymod:Straight"
