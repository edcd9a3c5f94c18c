"""`bulletnav world metrics`, run in-process."""
import json
from pathlib import Path

from bulletnav.core.world.loader import load_world
from exit_code import cli as _run

ROOT = Path(__file__).resolve().parents[2]


def test_json_has_one_record_per_world_and_task(capfd):
    files = [ROOT / "worlds" / "lab-4-long-wall.toml", ROOT / "worlds" / "lab-6-turns.toml"]
    assert _run(["world", "metrics", *files, "--json"]) == 0
    out, err = capfd.readouterr()
    doc = json.loads(out)
    tasks = sum(len(load_world(f).tasks) for f in files)
    assert len(doc["records"]) == tasks and doc["robot"] == "tricycle" and doc["radius"] == 0.3509
    assert [(r["world"], r["task"]) for r in doc["records"]][:2] == [("lab-4-long-wall", 0), ("lab-4-long-wall", 1)]
    assert all(r["feasible"] and 0 <= r["difficulty"] <= 1 and r["tortuosity"] >= 1 for r in doc["records"])
    assert "lab-6-turns" in err and "tort" in err  # the tables


def test_a_bad_file_is_one_line_and_exit_2(capfd, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('name = "x"\n', encoding="utf-8")
    assert _run(["world", "metrics", ROOT / "worlds" / "lab-1-scattered.toml", bad, "--json"]) == 2
    out, err = capfd.readouterr()
    assert out == "" and len(err.strip().splitlines()) == 1 and str(bad) in err and "Traceback" not in err


def test_a_shipped_world_by_name_prints_its_table_on_stdout(capfd):
    assert _run(["world", "metrics", "lab-6-turns"]) == 0
    out, err = capfd.readouterr()
    assert out.startswith("lab-6-turns (lab-6-turns, C-space cells of 0.04 m)") and "tort" in out and err == ""
