"""Resource budgets (issue 25, core/budgets.py): an input the file checks accept but whose
work would blow up memory or time is refused with one line naming the budget, exit 2,
before the work starts -- or the work scales to fit. "Before the work starts" is an
event, not a timer: the heavy function is replaced by one that records being called."""
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from reliability_helpers import cli, one_error_line

import bulletnav.cli.episodes as episodes_cli
import bulletnav.cli.flow as flow_cli
import bulletnav.core.world.meshes as meshes
import bulletnav.core.world.metrics as metrics
from bulletnav import resources
from bulletnav.core.budgets import BUDGETS, Budget, Budgets
from bulletnav.core.geometry import Shapes2D, clearance, nearest_clearance
from bulletnav.core.world.cspace import cspace_grid
from bulletnav.core.world.loader import load_world
from bulletnav.errors import UserError
from bulletnav.plots.flow import flow_figure
from bulletnav.plots.save import figure_bytes
from bulletnav.runner.options import EpisodeOptions
from bulletnav.studies.flow import Flow


def arena_world(tmp_path, side: float, goal: float, extra: str = "") -> str:
    """A square arena of `side` m with one box and one task from (1, 1) to (goal, goal)."""
    path = tmp_path / f"arena-{side:g}.toml"
    path.write_text(f'name = "arena-{side:g}"\narena = [{side}, {side}]\n\n[[box]]\n'
                    f'center = [{side / 2}, {side / 2 + 2}]\nsize = [1, 1, 1]\n\n{extra}'
                    f'[[task]]\nstart = [1, 1, 0]\ngoal = [{goal}, {goal}]\n')
    return str(path)


@pytest.fixture()
def started(monkeypatch):
    """Names of the heavy steps that began (each replaced by a recorder)."""
    calls: list[str] = []

    def recorder(name):
        def record(*args, **kwargs):
            calls.append(name)
            raise AssertionError(f"{name} started")
        return record
    monkeypatch.setattr(metrics, "cspace_grid", recorder("cspace_grid"))
    monkeypatch.setattr(episodes_cli, "run_episode", recorder("run_episode"))
    monkeypatch.setattr(flow_cli, "compute_flow", recorder("compute_flow"))
    return calls


def test_world_metrics_refuses_a_1_km_arena_before_building_its_grid(tmp_path, capfd, started):
    world = arena_world(tmp_path, 1000, 999)
    assert cli(["world", "metrics", world, "--json"]) == 2
    out, err = capfd.readouterr()
    line = one_error_line(err)
    assert "100,000,000 cells" in line and "a C-space grid is 4,000,000 cells" in line and world in line
    assert out == "" and started == []


def test_world_metrics_coarsens_its_cell_to_fit_the_budget(tmp_path, capfd, monkeypatch):
    small = Budgets(metrics_cells=Budget("world metrics", 10_000, "cells", "a test's budget"))
    monkeypatch.setattr(metrics, "BUDGETS", small)
    world = arena_world(tmp_path, 10, 9)  # 250 x 250 cells of 0.04 m: over 10,000
    assert cli(["world", "metrics", world, "--json"]) == 0
    record, = json.loads(capfd.readouterr().out)["records"]
    assert record["cell"] == 0.1 and record["feasible"]
    assert record["shortest_path_m"] == pytest.approx(8 * 2 ** 0.5, rel=0.02)


def test_a_100_m_arena_gets_metrics_at_a_cell_within_the_budget(tmp_path):
    world = load_world(arena_world(tmp_path, 100, 99))
    cell = metrics.metrics_cell(world)
    assert cell == 0.05 and (100 / cell) ** 2 <= BUDGETS.metrics_cells.limit


def test_a_c_space_grid_over_the_budget_is_refused_before_allocating(tmp_path):
    world = load_world(arena_world(tmp_path, 1000, 999))
    with pytest.raises(UserError, match="at 0.04 m cells is 625,000,000 cells; the budget of a C-space grid"):
        cspace_grid(world, 0.35)


def test_world_metrics_refuses_many_objects_on_a_large_arena(tmp_path, capfd, monkeypatch, started):
    boxes = "".join(f"[[box]]\ncenter = [{5 + 2 * i}, 20]\nsize = [0.5, 0.5, 1]\n\n" for i in range(40))
    world = arena_world(tmp_path, 200, 150, boxes)
    small = Budgets(metrics_pairs=Budget("world metrics", 1_000_000, "cell-shape pairs", "a test's budget"))
    monkeypatch.setattr(metrics, "BUDGETS", small)
    assert cli(["world", "metrics", world]) == 2
    line = one_error_line(capfd.readouterr().err)
    assert "41 shape parts" in line and "cell-shape pairs" in line and started == []


def test_grid_navigator_refuses_a_1_km_task_before_the_run_starts(tmp_path, capfd, started):
    world = arena_world(tmp_path, 1000, 999)
    assert cli(["run", world, "--navigator", "grid", "--robot", "point"]) == 2
    line = one_error_line(capfd.readouterr().err)
    assert "task 0: --navigator grid" in line and "100,801,600 cells" in line and started == []


def test_only_a_sonar_map_navigator_is_held_to_the_map_budget(tmp_path):
    world = load_world(arena_world(tmp_path, 1000, 999))
    episodes_cli.check_map_budget([world], EpisodeOptions(navigator="goal", robot="point"))
    with pytest.raises(UserError, match="the budget of a sonar-map navigator's grid is 500,000 cells"):
        episodes_cli.check_map_budget([world], EpisodeOptions(navigator="grid", robot="point"))


def test_flow_refuses_a_fine_spacing_on_a_1_km_arena(tmp_path, capfd, started):
    world, out = arena_world(tmp_path, 1000, 999), tmp_path / "flow.png"
    assert cli(["flow", world, "--goal", "999", "999", "--out", out]) == 2
    line = one_error_line(capfd.readouterr().err)
    assert "25,000,000 cells" in line and "at least 5 m here" in line
    assert started == [] and not out.exists()


def test_the_flow_of_a_100_m_arena_is_drawn_at_world_show_size(tmp_path):
    world = load_world(arena_world(tmp_path, 100, 99))
    xs = ys = np.arange(2.5, 100, 5.0)
    flow = Flow(xs, ys, np.zeros((20, 20)), np.zeros((20, 20), bool), 0, (99.0, 99.0), (1.0, 1.0),
                np.zeros((20, 20), bool))
    fig = flow_figure(world, flow, "reactive")
    width, height = fig.get_size_inches() * fig.dpi
    png = figure_bytes(fig, "png")
    assert width * height < 2_000 ** 2 and png.startswith(b"\x89PNG")


def test_a_picture_over_the_pixel_budget_is_refused_before_drawing(monkeypatch):
    import matplotlib.pyplot as plt
    fig = plt.figure(figsize=(1000, 1000), dpi=110)
    monkeypatch.setattr(fig, "savefig", lambda *a, **k: pytest.fail("savefig started"))
    with pytest.raises(UserError, match=r"110000 x 110000 picture has 12,100,000,000 pixels") as err:
        figure_bytes(fig, "png")
    assert "\n" not in str(err.value) and not plt.fignum_exists(fig.number)


def cylinder_world(tmp_path, count: int, sections: int = 4999) -> str:
    """`count` meshes of one cylinder of 4 x sections triangles (19,996 by default) in a 12 m arena."""
    trimesh = pytest.importorskip("trimesh")
    solid = trimesh.creation.cylinder(radius=0.3, height=1.0, sections=sections)
    solid.apply_translation([0, 0, 0.5])
    solid.export(tmp_path / "cyl.stl")
    meshes = "".join(f'[[mesh]]\nfile = "cyl.stl"\ncenter = [{2 + 1.5 * (i % 6)}, {2 + 1.5 * (i // 6)}]\n\n'
                     for i in range(count))
    return arena_world(tmp_path, 12, 11, meshes)


def test_meshes_over_the_triangle_budget_are_one_line(tmp_path, capfd, started):
    world = cylinder_world(tmp_path, 17)
    assert cli(["run", world, "--navigator", "goal", "--robot", "point"]) == 2
    line = one_error_line(capfd.readouterr().err)
    assert "its 17 meshes hold 339,932 triangles in all" in line and "is 320,000 triangles" in line
    assert started == []


def test_mesh_files_over_the_byte_budget_are_refused_before_any_is_read(tmp_path, capfd, monkeypatch):
    world = Path(cylinder_world(tmp_path, 2, sections=200))  # one file of 40,084 bytes, named twice
    (tmp_path / "other.stl").write_bytes((tmp_path / "cyl.stl").read_bytes())
    world.write_text(world.read_text().replace('file = "cyl.stl"', 'file = "other.stl"', 1))
    monkeypatch.setattr(meshes, "BUDGETS", Budgets(world_mesh_bytes=Budget("a world's mesh files", 50_000,
                                                                           "bytes in all", "a test's budget")))
    monkeypatch.setattr(meshes, "place_mesh", lambda *a, **k: pytest.fail("a mesh was read"))
    assert cli(["run", world, "--navigator", "goal", "--robot", "point"]) == 2
    line = one_error_line(capfd.readouterr().err)
    assert "its 2 mesh files hold 80,168 bytes in all; the budget of a world's mesh files is 50,000" in line


def test_the_step_clearance_meets_only_the_mesh_edges_near_the_robot(tmp_path):
    """nearest_clearance (Rig.clearance each step) equals the full clearance's minimum, bit for bit."""
    shipped = load_world(resources.worlds_dir() / "office-1-chairs-tables.toml")
    rng = np.random.default_rng(25)
    for world in (load_world(cylinder_world(tmp_path, 4, sections=200)), shipped):
        shapes = Shapes2D.from_world(world)
        for centre in rng.uniform(0.0, min(world.arena), (20, 2)):
            footprint = centre + rng.uniform(-0.4, 0.4, (100, 2))
            assert nearest_clearance(shapes, footprint) == float(clearance(shapes, footprint).min())


MEASURE = ("import resource, sys\nfrom bulletnav.cli import main\ncode = main(sys.argv[1:])\n"
           "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, code, file=sys.stderr)")


@pytest.mark.slow
def test_world_metrics_of_a_100_m_arena_stays_within_a_gigabyte(tmp_path):
    """Full size (about 25 s): the C-space at 0.05 m cells, its max RSS measured in a fresh process."""
    world = arena_world(tmp_path, 100, 99)
    done = subprocess.run([sys.executable, "-c", MEASURE, "world", "metrics", world, "--json"],
                          capture_output=True, text=True, timeout=900, check=False)
    max_rss_kb, code = map(int, done.stderr.split()[-2:])
    record, = json.loads(done.stdout)["records"]
    assert code == 0 and record["cell"] == 0.05 and record["feasible"] and max_rss_kb < 1_000_000
