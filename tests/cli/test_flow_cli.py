"""`bulletnav flow`: picture written, JSON counts, one-line errors."""
import json
from pathlib import Path

import pytest

from bulletnav.cli import main
from exit_code import cli

FIG5D = str(Path(__file__).parents[1] / "fixtures" / "fig5d.toml")


def test_flow_writes_png_and_json(tmp_path, capfd):
    out = tmp_path / "flow.png"
    code = main(["flow", FIG5D, "--goal", "7", "3", "--navigator", "potential", "--spacing", "0.5",
                 "--out", str(out), "--json"])
    doc = json.loads(capfd.readouterr().out)
    assert code == 0 and out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert doc["world"] == "fig5d" and doc["navigator"] == "potential" and doc["grid"] == [16, 12]
    assert 0 <= doc["trap_cells"] <= doc["facing_cells"] <= doc["cells"] and doc["start"] == [1.0, 3.1]
    assert doc["point_radius"] == 0.0


def test_a_wider_robot_stands_in_fewer_cells(tmp_path, capfd):
    cells = []
    for radius in ("0", "0.3"):
        assert main(["flow", FIG5D, "--goal", "7", "3", "--navigator", "potential", "--spacing", "0.5",
                     "--point-radius", radius, "--out", str(tmp_path / "f.png"), "--json"]) == 0
        cells.append(json.loads(capfd.readouterr().out)["cells"])
    assert cells[1] < cells[0]


@pytest.mark.parametrize("argv, needle", [
    (["--goal", "9", "3"], "--goal 9 3: outside the arena"),
    (["--goal", "4", "3"], "--goal 4 3: inside or touching an object"),
    (["--goal", "7", "3", "--spacing", "-1"], "--spacing"),
    (["--goal", "7", "3", "--point-radius", "1"], "--point-radius"),
    (["--goal", "7", "3", "--navigator", "magic"], "--navigator"),
    (["--goal", "7", "3", "--model", "/no/such.safetensors", "--navigator", "context"], "--model"),
])
def test_bad_input_is_one_line_exit_2(tmp_path, capfd, argv, needle):
    code = cli(["flow", FIG5D, "--out", str(tmp_path / "f.png"), *argv])
    err = capfd.readouterr().err.strip()
    assert code == 2
    assert needle in err and len(err.splitlines()) == 1
    assert not (tmp_path / "f.png").exists()
