"""`bulletnav robot circle|straight`: JSON on stdout, one-line errors, exit codes."""
import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

from bulletnav.cli import main
from exit_code import cli
from patience import HUNG

BULLETNAV = str(Path(sys.executable).with_name("bulletnav"))


def _run(*args):
    return subprocess.run([BULLETNAV, "robot", *args], capture_output=True, text=True, timeout=HUNG)


def test_circle_json_is_one_clean_document_and_repeats():
    args = ("circle", "--steer", "30", "--speed", "0.5", "--seconds", "8", "--slip", "off",
            "--heading", "25", "--json")
    first, second = _run(*args), _run(*args)
    assert first.returncode == 0, first.stderr
    doc = json.loads(first.stdout)
    assert {"radius_measured", "radius_kinematic", "radius_spread", "final_drift"} <= set(doc)
    assert doc["radius_kinematic"] == pytest.approx(0.4 / math.tan(math.radians(30)))
    assert doc["radius_measured"] == pytest.approx(doc["radius_kinematic"], rel=0.05)
    assert first.stdout == second.stdout  # deterministic, no timings


def test_straight_json_with_the_default_slip(capfd):
    assert main(["robot", "straight", "--speed", "0.5", "--distance", "3", "--json"]) == 0
    doc = json.loads(capfd.readouterr().out)
    assert {"distance_true", "distance_odometry", "final_drift"} <= set(doc)
    assert doc["slip"] == "on"
    assert doc["distance_odometry"] == pytest.approx(3.0, abs=0.11)  # stops within one step
    assert 0.0 < doc["final_drift"] < 0.3


def test_human_output_without_json(capfd):
    assert main(["robot", "straight", "--speed", "0.5", "--distance", "0.5", "--slip", "off"]) == 0
    out = capfd.readouterr().out
    assert "distance_true" in out and "final_drift" in out


@pytest.mark.parametrize("args,needle", [
    (["circle", "--steer", "50", "--speed", "0.3", "--seconds", "10"], "--steer"),
    (["circle", "--steer", "-45.5", "--speed", "0.3", "--seconds", "10"], "--steer"),
    (["circle", "--steer", "0", "--speed", "0.3", "--seconds", "10"], "--steer"),
    (["circle", "--steer", "nan", "--speed", "0.3", "--seconds", "10"], "--steer"),
    (["circle", "--steer", "30", "--speed", "-0.3", "--seconds", "10"], "--speed"),
    (["circle", "--steer", "30", "--speed", "5", "--seconds", "10"], "--speed"),
    (["circle", "--steer", "30", "--speed", "0.3", "--seconds", "-1"], "--seconds"),
    (["circle", "--steer", "30", "--speed", "0.3", "--seconds", "inf"], "--seconds"),
    (["circle", "--steer", "10", "--speed", "0.3", "--seconds", "2"], "--seconds"),
    (["circle", "--steer", "30", "--speed", "0.3", "--seconds", "10", "--slip", "maybe"], "--slip"),
    (["circle", "--steer", "30", "--speed", "0.3", "--seconds", "10", "--heading", "nan"], "--heading"),
    (["straight", "--speed", "0.3", "--distance", "-2"], "--distance"),
    (["straight", "--speed", "0.3"], "--distance"),
])
def test_bad_values_exit_2_with_one_line(args, needle, capfd):
    code = cli(["robot", *args])
    captured = capfd.readouterr()
    assert code == 2
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0] and "Traceback" not in captured.err


def test_bad_urdf_exits_2_before_pybullet(tmp_path):
    bad = tmp_path / "broken.urdf"
    bad.write_text('<robot name="r"><link name="a"/><joint name="j" type="revolute">')
    done = _run("straight", "--speed", "0.3", "--distance", "1", "--urdf", str(bad), "--json")
    assert done.returncode == 2 and done.stdout == ""
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"bulletnav: error: {bad}: malformed XML")
