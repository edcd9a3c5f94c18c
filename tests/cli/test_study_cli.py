"""`bulletnav study surfaces`: quick run writes table, plots and JSON; bad input is one line."""
import json

import pytest

from bulletnav.cli import main
from exit_code import cli


def test_quick_study_writes_everything(tmp_path, capfd):
    out = tmp_path / "study"
    code = main(["study", "surfaces", "--quick", "--json", "--out", str(out), "--workers", "2",
                 "--navigator", "vfh", "--no-progress"])
    captured = capfd.readouterr()
    doc = json.loads(captured.out)
    assert code == 0 and doc["quick"] and doc["runs"] == 2 * len(doc["conditions"]) == 20
    labels = [r["label"] for r in doc["conditions"]]
    assert {"corrugated", "smooth", "mixed (smooth cartons)", "ideal sonar"} <= set(labels)
    for r in doc["conditions"]:
        assert r["runs"] == 2 and abs(r["success_rate"] + r["collision_rate"] + r["failure_rate"] - 1) < 1e-9
    assert set(doc["findings"]) == {"corrugated_look_wider", "smooth_missed_and_hit"}
    for name in ("surfaces.json", "surfaces.md", "surfaces-rates.png", "surfaces-sweeps.png", "results.jsonl"):
        assert (out / name).stat().st_size > 0
    assert "| condition |" in (out / "surfaces.md").read_text() and "hold" in captured.err
    assert json.loads((out / "surfaces.json").read_text())["conditions"] == doc["conditions"]


@pytest.mark.parametrize("argv, needle", [(["--workers", "0"], "--workers"),
                                          (["--navigator", "reactive"], "--navigator")])
def test_bad_options_exit_2(tmp_path, capfd, argv, needle):
    code = cli(["study", "surfaces", "--out", str(tmp_path), *argv])
    err = capfd.readouterr().err.strip()
    assert code == 2 and needle in err and len(err.splitlines()) == 1


def test_out_that_is_a_file_is_one_line(tmp_path, capfd):
    f = tmp_path / "file"
    f.write_text("x")
    assert main(["study", "surfaces", "--quick", "--out", str(f / "sub")]) == 2
    err = capfd.readouterr().err.strip()
    assert "--out" in err and len(err.splitlines()) == 1
