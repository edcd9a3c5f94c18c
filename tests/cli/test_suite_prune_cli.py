"""`bulletnav suite prune` in-process: journal and eval --json input, files written and
deleted, idempotence, refusals (exit 2, one line naming the key, nothing written), and
the shipped suite as `suite make --seed 0` then `suite prune` with worlds/suite/oracle.jsonl."""
import json

import pytest

from bulletnav.resources import worlds_dir
from bulletnav.runner.journal import HEADER_LINE
from bulletnav.studies.suite_prune import LAB_SETTING
from exit_code import cli

HEADER = "world,task,family,tier,file,shortest_path_m,difficulty"
SUITE = f"{HEADER}\na,0,rooms,1,a.toml,4.5,0.3\na,1,rooms,1,a.toml,5,0.4\nb,0,u-cups,3,b.toml,7.25,0.8\n"
OUTCOMES = {("a", 0): "success", ("a", 1): "collision", ("b", 0): "success"}


def _row(world, task, outcome, **options):
    return {"key": f"{world}/{task}/0123456789abcdef", "world": world, "task": task, "seed": 0, "outcome": outcome,
            "steps": 10, "path_length": 4.0, "path_ratio": 1.0, "undulations": 0, "undulations_per_1000": 0.0,
            "min_clearance": 0.1, "final_drift": 0.0, "odometry_drift": 0.0, "goal_error": 0.2,
            "navigator": "oracle", "robot": "tricycle", "model_digest": "",
            "options": {**LAB_SETTING, "seed": 0, **options}}


def _journal(path, rows):
    path.write_text("".join(json.dumps(r) + "\n" for r in [json.loads(HEADER_LINE), *rows]))
    return path


@pytest.fixture()
def suite(tmp_path):
    folder = tmp_path / "s"
    folder.mkdir()
    (folder / "suite.csv").write_text(SUITE)
    for name in ("a", "b"):
        (folder / f"{name}.toml").write_text(f'name = "{name}"\n')
    return folder


def _files(folder):
    return {p.name: p.read_bytes() for p in folder.iterdir()}


def test_prune_from_a_journal_then_again_changes_nothing(suite, tmp_path, capfd):
    rows = [_row(w, t, o) for (w, t), o in OUTCOMES.items()]
    results = _journal(tmp_path / "oracle.jsonl", rows)
    assert cli(["suite", "prune", suite, "--results", results, "--json"]) == 0
    out, err = capfd.readouterr()
    doc = json.loads(out)
    assert doc["removed"] == 1 and doc["kept"] == 2 and doc["dir"] == str(suite)
    assert doc["tasks"] == [{"world": "a", "task": 1, "family": "rooms", "tier": 1, "file": "a.toml",
                             "shortest_path_m": 5.0, "difficulty": 0.4, "outcome": "collision"}]
    assert err.startswith("removed 1 of 3 tasks as infeasible for the oracle (1 collision); 2 remain")
    assert (suite / "suite.csv").read_text() == SUITE.replace("a,1,rooms,1,a.toml,5,0.4\n", "")
    assert (suite / "infeasible.csv").read_text() == f"{HEADER},outcome\na,1,rooms,1,a.toml,5,0.4,collision\n"
    before = _files(suite)
    assert cli(["suite", "prune", suite, "--results", results]) == 0
    assert capfd.readouterr().out.startswith("removed 0 of 2 tasks as infeasible for the oracle; 2 remain")
    assert _files(suite) == before


def test_prune_from_an_eval_json_document_deletes_the_emptied_world(suite, tmp_path, capfd):
    eps = [{k: v for k, v in _row(w, t, "failure" if w == "b" else "success").items() if k != "key"}
           for (w, t) in OUTCOMES]
    (tmp_path / "r.json").write_text(json.dumps({"runs": 3, "episodes": eps, "options": LAB_SETTING}))
    assert cli(["suite", "prune", suite, "--results", tmp_path / "r.json"]) == 0
    assert "(1 failure); 2 remain" in capfd.readouterr().out  # the result on stdout
    assert sorted(p.name for p in suite.iterdir()) == ["a.toml", "infeasible.csv", "suite.csv"]


@pytest.mark.parametrize("change, words", [
    ({"navigator": "vfh"}, "options.navigator is 'vfh'"),
    ({"dynamics": "kinematic"}, "options.dynamics is 'kinematic'"),
    ({"sonar": "ideal"}, "options.sonar is 'ideal'"),
    ({"pose": "truth"}, "options.pose is 'truth'"),
    (None, "world b task 0 of suite.csv"),
])
def test_runs_that_cannot_prune_are_refused_and_nothing_written(suite, tmp_path, capfd, change, words):
    rows = [_row(w, t, o, **((change or {}) if w == "b" else {})) for (w, t), o in OUTCOMES.items()
            if change is not None or w != "b"]
    _refused(suite, _journal(tmp_path / "r.jsonl", rows), capfd, words)


@pytest.mark.parametrize("text, words", [
    ("not json at all\n", "neither a results journal nor an eval --json document"),
    ('{"runs": 3}', "no `episodes` list"),
    (None, "cannot read"),
])
def test_unreadable_results_are_refused(suite, tmp_path, capfd, text, words):
    path = tmp_path / "r.json"
    if text is not None:
        path.write_text(text)
    _refused(suite, path, capfd, words)


def _refused(suite, results, capfd, words):
    before = _files(suite)
    assert cli(["suite", "prune", suite, "--results", results]) == 2
    err = capfd.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err and words in err, err
    assert str(results) in err and _files(suite) == before


@pytest.mark.slow
def test_make_seed_0_then_prune_with_the_shipped_oracle_runs_is_the_shipped_suite(tmp_path, capfd):
    """About 45 s: every file of worlds/suite, byte for byte, and the pruned worlds gone."""
    shipped, out = worlds_dir() / "suite", tmp_path / "suite"
    assert cli(["suite", "make", "--seed", "0", "--out", out]) == 0
    assert cli(["suite", "prune", out, "--results", shipped / "oracle.jsonl"]) == 0
    assert "removed 5 of 162 tasks" in capfd.readouterr().out
    made = _files(out)
    assert made == {k: v for k, v in _files(shipped).items() if k != "oracle.jsonl"}
    named = {line.split(",")[4] for line in made["suite.csv"].decode().splitlines()[1:]}
    assert {n for n in made if n.endswith(".toml")} == named  # a world no task names is gone
    assert "infeasible.csv" in made and len(made["infeasible.csv"].decode().splitlines()) == 6
