"""`bulletnav world check`: exit codes, one line per problem, --json, no tracebacks."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from bulletnav.cli import main
from bulletnav.resources import worlds_dir
from patience import HUNG

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "core" / "world"))
from worlddocs import RULE_CASES, base_doc, to_toml  # noqa: E402

BULLETNAV = Path(sys.executable).parent / "bulletnav"


def good_file(tmp_path, name="good.toml"):
    path = tmp_path / name
    path.write_text(to_toml(base_doc()))
    return path


@pytest.mark.parametrize("edit, where, fragment", [c[1:] for c in RULE_CASES],
                         ids=[c[0] for c in RULE_CASES])
def test_each_bad_file_exits_2_with_one_line(tmp_path, capfd, edit, where, fragment):
    doc = base_doc()
    edit(doc)
    path = tmp_path / "bad.toml"
    path.write_text(to_toml(doc))
    assert main(["world", "check", str(path)]) == 2
    out, err = capfd.readouterr()
    lines = err.splitlines()
    assert out == "" and len(lines) == 1, err
    assert lines[0].startswith(f"{path}: {where}: ") and fragment in lines[0]


def test_valid_file_exits_0(tmp_path, capfd):
    path = good_file(tmp_path)
    assert main(["world", "check", str(path)]) == 0
    out, err = capfd.readouterr()
    assert err == "" and out == f"ok {path}: 2 boxes, 2 cylinders, 2 tasks\n"


def _mixed_files(tmp_path) -> list[str]:
    bad = tmp_path / "bad.toml"
    bad.write_text(to_toml(base_doc()).replace('"name" = "lab-t"', '"nmae" = "lab-t"'))
    binary = tmp_path / "garbage.toml"
    binary.write_bytes(bytes(range(256)) * 4)
    empty = tmp_path / "empty.toml"
    empty.write_bytes(b"")
    folder = tmp_path / "folder"
    folder.mkdir()
    return [str(p) for p in (good_file(tmp_path), bad, binary, empty, folder, tmp_path / "missing.toml")]


def test_mixed_files_report_each_problem(tmp_path, capfd):
    files = _mixed_files(tmp_path)
    assert main(["world", "check", *files]) == 2
    out, err = capfd.readouterr()
    lines = [""] + err.splitlines()  # the problems on stderr, the result on stdout
    assert out == f"ok {files[0]}: 2 boxes, 2 cylinders, 2 tasks\n" and "Traceback" not in err
    assert lines[1:3] == [f"{files[1]}: nmae: unknown key (did you mean 'name'?)",
                          f"{files[1]}: name: required key is missing"]
    assert lines[3].startswith(f"{files[2]}: not UTF-8 text")
    assert lines[4].startswith(f"{files[3]}: empty file")
    assert lines[5] == f"{files[4]}: is a directory, not a world file"
    assert lines[6] == f"{files[5]}: file not found" and len(lines) == 7


def test_json(tmp_path, capfd):
    files = _mixed_files(tmp_path)
    assert main(["world", "check", "--json", *files[:2]]) == 2
    out, err = capfd.readouterr()
    doc = json.loads(out)
    assert doc["valid"] is False and [f["file"] for f in doc["files"]] == files[:2]
    good, bad = doc["files"]
    assert good == {"file": files[0], "valid": True, "errors": [], "boxes": 2, "cylinders": 2,
                    "meshes": 0, "tasks": 2}
    assert bad["valid"] is False and len(bad["errors"]) == 2 and bad["boxes"] is None
    assert err.splitlines()[0].startswith("ok ")
    assert main(["world", "check", "--json", files[0]]) == 0
    assert json.loads(capfd.readouterr().out)["valid"] is True


def test_console_script_never_tracebacks(tmp_path):
    files = _mixed_files(tmp_path)
    done = subprocess.run([str(BULLETNAV), "world", "check", "--json", *files],
                          capture_output=True, text=True, timeout=HUNG)
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert json.loads(done.stdout)["valid"] is False
    assert len(done.stderr.splitlines()) == 7
    done = subprocess.run([str(BULLETNAV), "world", "check", files[0]],
                          capture_output=True, text=True, timeout=HUNG)
    assert done.returncode == 0 and done.stderr == "" and done.stdout.startswith("ok ")  # the result on stdout


def test_shipped_worlds_are_valid(capfd):
    files = sorted(str(p) for p in worlds_dir().glob("*.toml"))
    if not files:
        pytest.skip("no worlds/*.toml shipped yet")
    assert main(["world", "check", *files]) == 0, capfd.readouterr().err
    assert capfd.readouterr().out.count("\nok ") + 1 == len(files)


def test_a_shipped_world_is_checked_by_its_name(capfd):
    assert main(["world", "check", "lab-1-scattered"]) == 0
    out, err = capfd.readouterr()
    assert out.startswith("ok lab-1-scattered: 8 boxes") and err == ""
