"""`bulletnav run|eval|lab`: exit codes, one-line errors, JSON purity."""
import json
import subprocess
import sys
from pathlib import Path

import pytest

from exit_code import cli as main
from patience import HUNG

BULLETNAV = str(Path(sys.executable).with_name("bulletnav"))


# one box between two tasks, shared with the other CLI test folders
WORLD = (Path(__file__).resolve().parents[1] / "fixtures" / "duo.toml").read_text()
POINT_TEACHER = ["--navigator", "teacher", "--robot", "point", "--sonar", "ideal"]


@pytest.fixture()
def world(tmp_path):
    path = tmp_path / "duo.toml"
    path.write_text(WORLD)
    return str(path)


def _one_error_line(err: str) -> str:
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


def test_run_json_is_the_only_stdout_and_success_exits_0(world):
    proc = subprocess.run([BULLETNAV, "run", world, *POINT_TEACHER,
                           "--json"], capture_output=True, text=True, timeout=HUNG)
    assert proc.returncode == 0, proc.stderr
    run = json.loads(proc.stdout)  # exactly one JSON document
    assert run["outcome"] == "success" and run["world"] == "duo" and run["task"] == 0
    assert {"steps", "path_length", "undulations_per_1000", "final_drift", "seed"} <= set(run)


def test_run_that_collides_or_fails_exits_1(world, capfd):
    # a 3-step budget cannot reach a goal 3 m away: a failure outcome, reported
    assert main(["run", world, *POINT_TEACHER, "--max-steps", "3", "--json"]) == 1
    assert json.loads(capfd.readouterr().out)["outcome"] == "failure"


@pytest.mark.parametrize("argv, needle", [
    (["--navigator", "reactive", "--robot", "tricycle"], "--navigator reactive"),
    (["--sonar", "perfect"], "--sonar"),
    (["--task", "7"], "--task 7"),
    (["--task", "-1"], "--task"),
    (["--dt", "nan"], "--dt"),
    (["--model", "/no/such/weights.safetensors"], "--model"),
    (["--point-radius", "0.1"], "--point-radius: the tricycle collides by its footprint"),
    ([*POINT_TEACHER, "--point-radius", "0.51"], "--point-radius"),
    ([*POINT_TEACHER, "--point-radius", "-0.01"], "--point-radius"),
    ([*POINT_TEACHER, "--point-radius", "inf"], "--point-radius"),
    (["--variant", "nonsense"], "--variant"),
    (["--variant", "context-paper"], "--variant context-paper"),  # a point net on the tricycle
    (["--robot", "point", "--variant", "tricycle-paper"], "--variant tricycle-paper"),
    (["--navigator", "teacher", "--variant", "tricycle-paper"], "--variant"),
])
def test_bad_options_exit_2_with_one_line(world, capfd, argv, needle):
    assert main(["run", world, *argv]) == 2
    assert needle in _one_error_line(capfd.readouterr().err)


def test_point_radius_is_a_run_option(tmp_path, capfd):
    # a box whose face is 0.3 m beside the straight route: a point (or a 0.25 m disc) passes,
    # a 0.35 m disc hits it
    world = tmp_path / "beside.toml"
    world.write_text('name = "beside"\narena = [4.0, 3.0]\n[[box]]\ncenter = [2.0, 2.0]\n'
                     'size = [0.4, 0.4, 0.6]\n[[task]]\nstart = [0.5, 1.5, 0.0]\ngoal = [3.5, 1.5]\n')
    for radius, outcome in (("0", "success"), ("0.25", "success"), ("0.35", "collision")):
        code = main(["run", str(world), *POINT_TEACHER, "--navigator", "goal", "--point-radius", radius,
                     "--json"])
        run = json.loads(capfd.readouterr().out)
        assert (code, run["outcome"]) == ((0 if outcome == "success" else 1), outcome)
        assert run["options"]["point_radius"] == float(radius)


def test_missing_world_exits_2(capfd):
    assert main(["eval", "no-such-world", "--json"]) == 2
    assert "no-such-world" in _one_error_line(capfd.readouterr().err)
    assert capfd.readouterr().out == ""


def test_eval_json_and_results_file(world, tmp_path, capfd):
    results = tmp_path / "r.jsonl"
    argv = ["eval", world, *POINT_TEACHER, "--workers", "2", "--no-progress", "--json",
            "--results", str(results)]
    assert main(argv) == 0
    doc = json.loads(capfd.readouterr().out)
    assert doc["runs"] == 2 and len(doc["episodes"]) == 2
    assert {"success_rate", "collision_rate", "failure_rate", "undulations_per_1000"} <= set(doc)
    assert len(results.read_text().splitlines()) == 1 + 2  # the journal's header line, 2 rows
    assert main(argv) == 0  # resumed: nothing left to run, same document
    assert json.loads(capfd.readouterr().out) == doc


def test_lab_unwritable_out_exits_2(tmp_path, capfd):
    blocker = tmp_path / "file"
    blocker.write_text("")
    assert main(["lab", "--out", str(blocker / "sub"), "--json"]) == 2
    assert "--out" in _one_error_line(capfd.readouterr().err)


def test_lab_writes_per_run_results_and_resumes(tmp_path):
    from bulletnav.core.world.loader import parse_world
    from bulletnav.studies.lab import run_lab
    world = parse_world(WORLD, "duo.toml")
    doc, text = run_lab(tmp_path, workers=2, progress=False, worlds=[world])
    assert doc["runs"] == 2 and doc["paper"]["success_rate"] == 32 / 38
    assert doc["options"]["dynamics"] == "bullet" and doc["options"]["pose"] == "odometry"
    assert sorted(p.name for p in (tmp_path / "runs").iterdir()) == ["duo-task00.json", "duo-task01.json"]
    assert json.loads((tmp_path / "lab.json").read_text())["runs"] == 2
    assert "| experiment (bulletnav lab) | aggregated | 2 |" in text and doc["recipe"] == "aggregated"
    again, _ = run_lab(tmp_path, workers=2, progress=False, worlds=[world])  # all from results.jsonl
    assert again == doc


@pytest.mark.slow
def test_full_lab_json(tmp_path):
    proc = subprocess.run([BULLETNAV, "lab", "--out", str(tmp_path), "--json", "--no-progress"],
                          capture_output=True, text=True, timeout=HUNG)
    assert proc.returncode == 0, proc.stderr
    doc = json.loads(proc.stdout)
    assert doc["runs"] == 38 and len(doc["worlds"]) == 7


def test_variant_runs_the_shipped_net_of_that_name(world, capfd):
    from bulletnav.nets.weights import shipped_path
    argv = ["run", world, "--robot", "point", "--sonar", "ideal", "--json"]
    main(argv)
    default = json.loads(capfd.readouterr().out)
    main([*argv, "--variant", "context-paper"])
    paper = json.loads(capfd.readouterr().out)
    assert paper["model_digest"] and paper["model_digest"] != default["model_digest"]
    both = ["--variant", "context-paper", "--model", str(shipped_path("context"))]
    assert main([*argv, *both]) == 2
    assert "--variant" in _one_error_line(capfd.readouterr().err)


def test_lab_recipe_paper_runs_the_paper_budget_net(tmp_path, capfd):
    from bulletnav.core.world.loader import parse_world
    from bulletnav.nets.weights import shipped_path
    from bulletnav.studies.lab import run_lab
    doc, text = run_lab(tmp_path, workers=1, progress=False, worlds=[parse_world(WORLD, "duo.toml")],
                        recipe="paper")
    assert doc["recipe"] == "paper" and doc["options"]["variant"] == "tricycle-paper"
    assert "| experiment (bulletnav lab, paper recipe) | paper | 2 |" in text
    capfd.readouterr()  # PyBullet's banner, when this test is the first to load it
    model = str(shipped_path("tricycle"))
    assert main(["lab", "--recipe", "paper", "--model", model, "--out", str(tmp_path / "o")]) == 2
    assert "--recipe paper" in _one_error_line(capfd.readouterr().err)
    assert not (tmp_path / "o").exists()
    assert main(["lab", "--recipe", "paper", "--navigator", "teacher", "--out", str(tmp_path / "o")]) == 2
    assert "--navigator teacher" in _one_error_line(capfd.readouterr().err)  # no net to pick
    assert not (tmp_path / "o").exists()
