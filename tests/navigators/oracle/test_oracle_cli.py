"""`--navigator oracle` on the command line: stdout is exactly the JSON, stderr has no OMPL
or nanobind lines, in run (the lab setting: PyBullet, slip, odometry), eval (worker
processes) and lab."""
import json
import subprocess
import sys
from pathlib import Path

from oracle_worlds import partition, toml

from bulletnav.studies.lab import run_lab
from patience import HUNG

BULLETNAV = str(Path(sys.executable).with_name("bulletnav"))
NOISE = ("nanobind", "leaked", "Warning:", "Error:", "RandomNumbers", "ompl")


def _bulletnav(*argv: str) -> subprocess.CompletedProcess:
    return subprocess.run([BULLETNAV, *argv], capture_output=True, text=True, timeout=HUNG)


def _clean(stderr: str) -> None:
    assert not [line for line in stderr.splitlines() if any(n in line for n in NOISE)], stderr


def test_run_in_the_lab_setting_prints_only_its_json(tmp_path):
    world = tmp_path / "partition.toml"
    world.write_text(toml())
    proc = _bulletnav("run", str(world), "--navigator", "oracle", "--json")
    assert proc.returncode == 0, proc.stderr
    run = json.loads(proc.stdout)  # exactly one JSON document and nothing else
    assert run["navigator"] == "oracle" and run["outcome"] == "success"
    assert run["options"]["dynamics"] == "bullet" and run["options"]["pose"] == "odometry"
    _clean(proc.stderr)


def test_eval_falls_back_per_episode_and_labels_the_oracle(tmp_path):
    world = tmp_path / "partition.toml"
    world.write_text(toml())
    proc = _bulletnav("eval", str(world), "--navigator", "oracle", "--dynamics", "kinematic", "--sonar", "ideal",
                      "--workers", "2", "--no-progress", "--json")
    assert proc.returncode == 0, proc.stderr
    doc = json.loads(proc.stdout)
    assert doc["runs"] == 2 and doc["success_rate"] == 1.0
    assert "oracle (privileged: true map) / tricycle" in proc.stderr  # the table row's label
    _clean(proc.stderr)


def test_lab_takes_the_oracle_and_labels_it(tmp_path):
    proc = _bulletnav("lab", "--help")
    assert proc.returncode == 0 and "oracle (privileged: true map)" in " ".join(proc.stdout.split())
    doc, text = run_lab(tmp_path, navigator="oracle", worlds=[partition()], workers=1, progress=False)
    assert doc["options"]["navigator"] == "oracle" and doc["options"]["sonar"] == "realistic"
    assert doc["label"] == "experiment (bulletnav lab, oracle (privileged: true map))" and doc["runs"] == 1
    assert doc["label"] in text
