"""Same command and seed -> the same bytes: runs of every navigator with every dynamics,
eval at 1 and 2 workers, datasets and weights.

Runs are short (a small step budget) and with the realistic sonar, so its noise and
dropout streams are in play; each is made twice in this process and one is also made in
a fresh process through the console script, so neither state left in a process nor the
process itself changes a byte.
"""
import json
import shutil
import subprocess

import pytest
from reliability_helpers import BULLETNAV, cli

from bulletnav.cli.episodes import NAV_CHOICES
from bulletnav.navigators.registry import navigator_names
from patience import HUNG

STEPS = ["--max-steps", "20", "--seed", "4", "--task", "1"]


def _configs() -> list[tuple[str, str, str]]:
    """(navigator, robot, dynamics): a point robot is always kinematic; reactive is point-only,
    shielded tricycle-only."""
    out = []
    for nav in NAV_CHOICES["navigator"]:
        if nav in navigator_names("point"):
            out.append((nav, "point", "kinematic"))
        if nav in navigator_names("tricycle"):
            out += [(nav, "tricycle", dyn) for dyn in NAV_CHOICES["dynamics"]]
    return out


def _run_json(world, nav, robot, dyn, capfd) -> str:
    code = cli(["run", world, "--navigator", nav, "--robot", robot, "--dynamics", dyn, *STEPS,
                "--json"])
    out = capfd.readouterr().out
    assert code in (0, 1), out
    return out


@pytest.mark.parametrize("nav,robot,dyn", _configs())
def test_run_twice_same_bytes(nav, robot, dyn, world, capfd):
    first = _run_json(world, nav, robot, dyn, capfd)
    assert _run_json(world, nav, robot, dyn, capfd) == first
    run = json.loads(first)
    assert run["navigator"] == nav and run["seed"] == 4 and run["steps"] >= 1


def test_run_in_a_fresh_process_same_bytes(world, capfd):
    args = ["run", world, "--navigator", "context", "--dynamics", "bullet", *STEPS, "--json"]
    proc = subprocess.run([BULLETNAV, *args], capture_output=True, text=True, timeout=HUNG)
    assert proc.returncode in (0, 1), proc.stderr
    assert proc.stdout == _run_json(world, "context", "tricycle", "bullet", capfd)


def test_eval_same_bytes_at_1_and_2_workers(world, capfd):
    args = ["eval", world, "--navigator", "context", "--dynamics", "bullet", "--max-steps", "20",
            "--no-progress", "--json"]
    assert cli(args + ["--workers", "1"]) == 0
    one = capfd.readouterr().out
    assert cli(args + ["--workers", "2"]) == 0
    assert capfd.readouterr().out == one and json.loads(one)["runs"] == 2


def _twice(argv: list, out, capfd) -> tuple[bytes, bytes]:
    """Write `out` twice with the same command (same path: the path is in weights' metadata)."""
    blobs = []
    for _ in range(2):
        assert cli([*argv, "--out", out]) == 0, capfd.readouterr().err
        blobs.append(out.read_bytes())
        out.unlink()
    capfd.readouterr()
    return blobs[0], blobs[1]


@pytest.mark.parametrize("kind,sensor", [("reactive", "bullet"), ("context", "analytic")])
def test_dataset_same_bytes(kind, sensor, tmp_path, capfd):
    argv = ["data", kind, "--size", "3", "--worlds", "1", "--sensor", sensor, "--seed", "2"]
    a, b = _twice(argv, tmp_path / "d.npz", capfd)
    assert a == b and len(a) > 1000


def test_weights_same_bytes_and_seed_matters(tmp_path, capfd):
    data = tmp_path / "d.npz"
    assert cli(["data", "reactive", "--size", "3", "--worlds", "1", "--out", data]) == 0
    argv = ["train", "--net", "reactive", "--algo", "rprop", "--epochs", "3", "--data", data]
    a, b = _twice([*argv, "--seed", "1"], tmp_path / "w.safetensors", capfd)
    assert a == b
    other, _ = _twice([*argv, "--seed", "2"], tmp_path / "w.safetensors", capfd)
    assert other != a  # the seed really reaches the initial weights
    shutil.rmtree(tmp_path, ignore_errors=True)
