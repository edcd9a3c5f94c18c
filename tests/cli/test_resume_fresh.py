"""`eval` and `lab` say on stderr how many runs they resumed from a results file; `--fresh`
starts over, and never removes a file that is not a results journal."""
from __future__ import annotations

import json
from pathlib import Path

import pytest

from bulletnav.core.world.loader import load_world
from bulletnav.runner.journal import HEADER_LINE
from exit_code import cli as main

DUO = Path(__file__).resolve().parents[1] / "fixtures" / "duo.toml"
POINT_TEACHER = ["--navigator", "teacher", "--robot", "point", "--sonar", "ideal", "--dynamics", "kinematic"]


def resumed_lines(err: str) -> list[str]:
    return [line for line in err.splitlines() if line.startswith("bulletnav: resumed")]


def test_eval_says_it_resumed_and_fresh_starts_over(tmp_path, capfd):
    results = tmp_path / "r.jsonl"
    argv = ["eval", DUO, *POINT_TEACHER, "--results", results, "--no-progress", "--json"]
    assert main(argv) == 0
    first = capfd.readouterr()
    assert resumed_lines(first.err) == []
    assert main(argv) == 0
    again = capfd.readouterr()
    assert resumed_lines(again.err) == [f"bulletnav: resumed 2 of 2 runs from {results} (--fresh starts over)"]
    assert json.loads(again.out) == json.loads(first.out)
    lines = results.read_text().splitlines()  # keep one finished run: the other runs again
    results.write_text("\n".join(lines[:2]) + "\n")
    assert main(argv) == 0
    assert resumed_lines(capfd.readouterr().err) == [
        f"bulletnav: resumed 1 of 2 runs from {results} (--fresh starts over)"]
    assert main([*argv, "--fresh"]) == 0
    fresh = capfd.readouterr()
    assert resumed_lines(fresh.err) == [] and f"discarded 2 finished runs in {results}" in fresh.err
    assert json.loads(fresh.out) == json.loads(first.out)
    assert results.read_text().splitlines()[0] == HEADER_LINE and len(results.read_text().splitlines()) == 3


@pytest.mark.parametrize("content", [b"[world]\nname = 'precious'\n", b"no newline at all", b"\x00\xff\n"])
def test_fresh_never_removes_a_file_that_is_no_journal(tmp_path, capfd, content):
    victim = tmp_path / "victim.toml"
    victim.write_bytes(content)
    assert main(["eval", DUO, *POINT_TEACHER, "--results", victim, "--fresh", "--no-progress"]) == 2
    err = capfd.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "not a bulletnav results journal" in err
    assert victim.read_bytes() == content


@pytest.fixture()
def small_lab(monkeypatch):
    """The lab command on the two tasks of duo.toml instead of the 38 lab runs."""
    import bulletnav.studies.lab as lab
    world = load_world(DUO)
    monkeypatch.setattr(lab, "shipped_worlds", lambda prefix: [world])


def test_lab_says_it_resumed_and_fresh_starts_over(tmp_path, capfd, small_lab):
    out = tmp_path / "lab"
    argv = ["lab", "--out", out, "--workers", "1", "--no-progress", "--json"]
    assert main(argv) == 0
    first = json.loads(capfd.readouterr().out)
    assert first["runs"] == 2
    assert main(argv) == 0
    again = capfd.readouterr()
    assert resumed_lines(again.err) == [
        f"bulletnav: resumed 2 of 2 runs from {out / 'results.jsonl'} (--fresh starts over)"]
    assert main([*argv, "--fresh"]) == 0
    fresh = capfd.readouterr()
    assert resumed_lines(fresh.err) == [] and json.loads(fresh.out) == first


def test_lab_fresh_keeps_a_results_file_that_is_no_journal(tmp_path, capfd, small_lab):
    out = tmp_path / "lab"
    out.mkdir()
    (out / "results.jsonl").write_text("my notes\n")
    assert main(["lab", "--out", out, "--fresh", "--no-progress"]) == 2
    assert "--out" in capfd.readouterr().err
    assert (out / "results.jsonl").read_text() == "my notes\n"
