"""`bulletnav eval --suite` on a tiny suite from the generator, checked by hand counts."""
import csv
import json

import pytest

from bulletnav.cli.eval_suite import suite_folder
from bulletnav.resources import models_dir, worlds_dir
from exit_code import cli as _run

NAV = ["--navigator", "teacher", "--robot", "point", "--sonar", "ideal", "--workers", "1", "--no-progress"]


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    """Two worlds of the generator (partitions, tiers 1 and 3), two tasks each."""
    out = tmp_path_factory.mktemp("tiny")
    assert _run(["suite", "make", "--seed", "1", "--worlds", "1", "--tasks", "2", "--families", "partitions",
                 "--out", out]) == 0
    rows = list(csv.DictReader((out / "suite.csv").open()))
    keep = [r for r in rows if r["tier"] in ("1", "3")]
    (out / "suite-partitions-t2-0.toml").unlink()
    with (out / "suite.csv").open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]), lineterminator="\n")
        w.writeheader()
        w.writerows(keep)
    return out, keep


def _by_hand(episodes, rows):
    """success, collision, path_ratio, spl of runs, from suite.csv's shortest paths."""
    short = {(r["world"], int(r["task"])): float(r["shortest_path_m"]) for r in rows}
    won = [e for e in episodes if e["outcome"] == "success"]
    spl = sum(short[e["world"], e["task"]] / max(e["path_length"], short[e["world"], e["task"]]) for e in won)
    ratio = [e["path_length"] / short[e["world"], e["task"]] for e in won]
    return {"runs": len(episodes), "success": round(len(won) / len(episodes), 4),
            "collision": round(sum(e["outcome"] == "collision" for e in episodes) / len(episodes), 4),
            "path_ratio": round(sum(ratio) / len(ratio), 4) if ratio else None,
            "spl": round(spl / len(episodes), 4)}


def test_tiers_and_families_match_hand_counts_and_resume(tiny, tmp_path, capfd):
    folder, rows = tiny
    results = tmp_path / "runs.jsonl"
    assert _run(["eval", "--suite", folder, *NAV, "--results", results, "--json"]) == 0
    doc = json.loads(capfd.readouterr().out)
    eps = doc["episodes"]
    assert [(e["world"], e["task"]) for e in eps] == [(r["world"], int(r["task"])) for r in rows]
    assert doc["label"] == "teacher / point (kinematic, ideal sonar, truth pose)"
    assert doc["runs"] == 4 and doc["success_count"] + doc["collision_count"] + doc["failure_count"] == 4
    for tier in ("1", "3"):
        mine = [e for e in eps if e["world"] == f"suite-partitions-t{tier}-0"]
        assert doc["tiers"][tier] == _by_hand(mine, rows)
    assert set(doc["tiers"]) == {"1", "3"} and doc["families"]["partitions"] == _by_hand(eps, rows)
    assert sum(b["runs"] for b in doc["difficulty_bins"]) == 4
    assert _run(["eval", "--suite", folder, *NAV, "--results", results, "--json"]) == 0
    again = capfd.readouterr()
    assert "resumed 4 of 4 runs" in again.err and json.loads(again.out)["tiers"] == doc["tiers"]
    (tmp_path / "r.json").write_text(json.dumps(doc))
    assert _run(["suite", "plot", tmp_path / "r.json", "--out", tmp_path / "p.png", "--json"]) == 0
    curve = json.loads(capfd.readouterr().out)["curves"][0]
    assert curve["label"] == doc["label"] and sum(curve["runs"]) == 4
    assert (tmp_path / "p.png").read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize("argv", [
    ["eval", *NAV],
    ["eval", "lab-1-scattered", "--suite", "SUITE", *NAV],
    ["eval", "--suite", "NOWHERE", *NAV],
    ["suite", "plot", "NOWHERE.json", "--out", "p.png"],
])
def test_bad_suite_input_is_one_line_exit_2(argv, tiny, capfd, tmp_path):
    argv = [str(tiny[0]) if a == "SUITE" else str(tmp_path / a) if a.startswith("NOWHERE") else a for a in argv]
    assert _run(argv) == 2
    err = capfd.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err, err


def test_suite_names_the_shipped_folder(tmp_path):
    assert suite_folder("suite") == worlds_dir() / "suite" and (suite_folder("suite") / "suite.csv").is_file()
    assert suite_folder(str(tmp_path)) == tmp_path  # a folder is taken as it is


@pytest.mark.parametrize("net, named", [(["--variant", "oracle-taught"], "context oracle-taught"),
                                        (["--model", "MODEL"], "context tricycle-36-18-7-rprop.safetensors")])
def test_label_names_the_net_so_curves_of_two_nets_differ(tiny, capfd, net, named):
    model = str(models_dir() / "tricycle-36-18-7-rprop.safetensors")
    argv = ["--navigator", "context", "--dynamics", "kinematic", "--sonar", "ideal", "--pose", "truth",
            "--workers", "1", "--no-progress", "--max-steps", "5", *[model if a == "MODEL" else a for a in net]]
    assert _run(["eval", "--suite", tiny[0], *argv, "--json"]) == 0
    assert json.loads(capfd.readouterr().out)["label"] == f"{named} / tricycle (kinematic, ideal sonar, truth pose)"
