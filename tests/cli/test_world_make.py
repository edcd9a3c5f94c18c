"""`bulletnav world random` and `bulletnav world show`, run in-process."""
import json

import pytest

from bulletnav.cli import main
from bulletnav.cli.world_make import random_text
from bulletnav.core.world.loader import parse_world, world_problems
from exit_code import cli as _run

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def _one_error_line(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


def test_fifty_seeds_are_valid_worlds(tmp_path):
    for seed in range(50):
        path = tmp_path / f"seed-{seed}.toml"
        path.write_text(random_text(seed), encoding="utf-8")
        assert world_problems(path) == [], seed
        world = parse_world(path.read_text(encoding="utf-8"), str(path))
        assert len(world.tasks) == 10 and world.boxes + world.cylinders


@pytest.mark.parametrize("seed", [0, 17, 123456])
def test_same_seed_same_bytes(seed):
    assert random_text(seed) == random_text(seed)
    assert random_text(seed) != random_text(seed + 1)


def test_random_writes_file_and_json(tmp_path, capfd):
    out = tmp_path / "r.toml"
    assert main(["world", "random", "--seed", "7", "--out", str(out), "--json"]) == 0
    stdout, err = capfd.readouterr()
    doc = json.loads(stdout)
    world = parse_world(out.read_text(), str(out))
    assert doc == {"file": str(out), "seed": 7, "boxes": len(world.boxes),
                   "cylinders": len(world.cylinders), "tasks": 10}
    assert out.read_text() == random_text(7) and world_problems(out) == []
    first = out.read_bytes()
    assert main(["world", "random", "--seed", "7", "--out", str(out)]) == 0
    assert out.read_bytes() == first
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no temporary left


def test_objects_option_changes_the_world(tmp_path, capfd):
    out = tmp_path / "few.toml"
    assert main(["world", "random", "--seed", "1", "--objects", "4", "--out", str(out), "--json"]) == 0
    doc = json.loads(capfd.readouterr().out)
    assert doc["boxes"] + doc["cylinders"] <= 4 and world_problems(out) == []


@pytest.mark.parametrize("argv, needle", [
    (["--out", "/no/such/folder/x.toml"], "--out"),
    (["--out", "{tmp}/x.toml", "--objects", "0"], "--objects"),
    (["--out", "{tmp}/x.toml", "--objects", "1000"], "--objects"),
    (["--out", "{tmp}/x.toml", "--seed", "-3"], "--seed"),
])
def test_random_bad_options_exit_2_with_one_line(tmp_path, capfd, argv, needle):
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    assert _run(["world", "random", *argv]) == 2
    stdout, err = capfd.readouterr()
    assert needle in _one_error_line(err) and stdout == ""
    assert not (tmp_path / "x.toml").exists()


def test_show_writes_a_png(tmp_path, capfd):
    world = tmp_path / "w.toml"
    world.write_text(random_text(2))
    png = tmp_path / "map.png"
    assert main(["world", "show", str(world), "--out", str(png)]) == 0
    data = png.read_bytes()
    assert len(data) > 10_000 and data.startswith(PNG_MAGIC)


@pytest.mark.parametrize("content, needle", [
    (None, "file not found"),
    ("name = 'x'\narena = [8.0, 6.0]\n", "task"),
    ("this is not toml", "not TOML"),
])
def test_show_bad_world_exits_2_with_one_line(tmp_path, capfd, content, needle):
    world = tmp_path / "bad.toml"
    if content is not None:
        world.write_text(content)
    png = tmp_path / "map.png"
    assert main(["world", "show", str(world), "--out", str(png)]) == 2
    line = _one_error_line(capfd.readouterr().err)
    assert "bad.toml" in line and needle in line and not png.exists()


def test_show_bad_out_folder_exits_2(tmp_path, capfd):
    world = tmp_path / "w.toml"
    world.write_text(random_text(0))
    assert main(["world", "show", str(world), "--out", str(tmp_path / "nope" / "m.png")]) == 2
    assert "--out" in _one_error_line(capfd.readouterr().err)


def test_show_draws_a_shipped_world_by_its_name(tmp_path, capfd):
    png = tmp_path / "lab.png"
    assert main(["world", "show", "lab-1-scattered", "--out", str(png)]) == 0
    assert png.read_bytes().startswith(PNG_MAGIC)
