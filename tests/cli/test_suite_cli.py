"""`bulletnav suite make|show`, run in-process."""
import json

from exit_code import cli as _run

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def test_make_same_seed_same_bytes_then_show(capfd, tmp_path):
    argv = ["suite", "make", "--seed", "2", "--worlds", "1", "--tasks", "1", "--families", "partitions"]
    assert _run([*argv, "--out", tmp_path / "a", "--json"]) == 0
    doc = json.loads(capfd.readouterr().out)
    assert doc["worlds"] == 3 and doc["tasks"] == 3 and set(doc["tiers"]) == {"1", "2", "3"}
    assert _run([*argv, "--out", tmp_path / "b"]) == 0
    names = sorted(p.name for p in (tmp_path / "a").iterdir())
    assert names == sorted(p.name for p in (tmp_path / "b").iterdir()) and "suite.csv" in names and len(names) == 4
    assert all((tmp_path / "a" / n).read_bytes() == (tmp_path / "b" / n).read_bytes() for n in names)
    header = (tmp_path / "a" / "suite.csv").read_text().splitlines()[0].split(",")
    assert header[:4] == ["world", "task", "family", "tier"] and {"shortest_path_m", "difficulty"} <= set(header)
    capfd.readouterr()
    assert _run(["suite", "show", tmp_path / "a", "--out", tmp_path / "s.png"]) == 0
    assert (tmp_path / "s.png").read_bytes().startswith(PNG_MAGIC)


def test_bad_input_is_one_line_exit_2(capfd, tmp_path):
    (tmp_path / "file").write_text("x")
    for argv in (["suite", "make", "--out", tmp_path / "file"],
                 ["suite", "make", "--out", tmp_path / "d", "--families", "castles"],
                 ["suite", "show", tmp_path / "nowhere", "--out", tmp_path / "s.png"]):
        assert _run(argv) == 2
        err = capfd.readouterr().err
        assert len(err.strip().splitlines()) == 1 and "Traceback" not in err, err
    assert not (tmp_path / "d").exists()
