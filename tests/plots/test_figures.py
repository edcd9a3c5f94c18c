"""Figures: the format comes from the file's extension (checked by the first bytes), other
extensions are one line and exit 2; the paper's tables as figures; the flow and gap labels."""
from __future__ import annotations

import json
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pytest

from bulletnav.core.metrics import wilson_interval
from bulletnav.core.world.loader import load_world
from bulletnav.learning.table1 import table1
from bulletnav.nets.dataset import from_arrays
from bulletnav.plots.flow import flow_figure, flow_title
from bulletnav.plots.paper import bars_figure, curves_figure, table1_curves, table_bars
from bulletnav.plots.save import figure_bytes
from bulletnav.plots.sonar import gap_figure
from bulletnav.studies.flow import compute_flow
from exit_code import cli as main

FIXTURES = Path(__file__).parents[1] / "fixtures"
FIG5D = FIXTURES / "fig5d.toml"
MAGIC = {"png": (b"\x89PNG\r\n\x1a\n",), "svg": (b"<?xml", b"<svg"), "pdf": (b"%PDF",)}


def is_format(data: bytes, fmt: str) -> bool:
    return data.startswith(MAGIC[fmt]) and (fmt != "svg" or b"<svg" in data[:400])


def one_line(err: str) -> bool:
    return len(err.strip().splitlines()) == 1 and "Traceback" not in err


@pytest.mark.parametrize("fmt", ["png", "svg", "pdf"])
def test_world_show_writes_the_extensions_format_and_json(tmp_path, capfd, fmt):
    out = tmp_path / f"map.{fmt.upper() if fmt == 'pdf' else fmt}"  # the case of the extension does not matter
    assert main(["world", "show", str(FIG5D), "--out", str(out), "--json"]) == 0
    doc = json.loads(capfd.readouterr().out)
    assert is_format(out.read_bytes(), fmt)
    assert doc == {"file": str(FIG5D), "world": "fig5d", "arena": [8.0, 6.0], "out": str(out), "format": fmt,
                   "boxes": 2, "cylinders": 1, "tasks": 1}


@pytest.mark.parametrize("argv", [
    ["world", "show", str(FIG5D)],
    ["flow", str(FIG5D), "--goal", "7", "3", "--spacing", "0.5"],
])
@pytest.mark.parametrize("name", ["x.jpg", "x", "x.png.txt"])
def test_other_extensions_exit_2_with_one_line_and_write_nothing(tmp_path, capfd, argv, name):
    assert main([*argv, "--out", str(tmp_path / name)]) == 2
    err = capfd.readouterr().err
    assert one_line(err) and "--out" in err and ".png, .svg, .pdf" in err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("fmt", ["svg", "pdf"])
def test_flow_writes_the_extensions_format(tmp_path, capfd, fmt):
    out = tmp_path / f"flow.{fmt}"
    assert main(["flow", str(FIG5D), "--goal", "7", "3", "--navigator", "potential", "--spacing", "0.5",
                 "--out", str(out)]) == 0
    assert is_format(out.read_bytes(), fmt)


def test_same_figure_same_bytes_in_every_format():
    for fmt in ("png", "svg", "pdf"):
        pictures = []
        for _ in range(2):
            fig, ax = plt.subplots()
            ax.plot([0, 1], [1, 0], label="a line")
            ax.legend()
            pictures.append(figure_bytes(fig, fmt))
        assert pictures[0] == pictures[1] and is_format(pictures[0], fmt)
    with pytest.raises(ValueError, match="format"):
        figure_bytes(plt.figure(), "jpg")


@pytest.fixture(scope="module")
def flows():
    world = load_world(FIG5D)
    return world, {nav: compute_flow(world, world.tasks[0].goal, nav, spacing=0.3) for nav in ("reactive", "context")}


def legend_texts(fig) -> list[str]:
    return [t.get_text() for ax in fig.axes if ax.get_legend() for t in ax.get_legend().get_texts()]


def test_flow_legend_lists_only_what_is_drawn(flows):
    world, by_nav = flows
    reactive = flow_figure(world, by_nav["reactive"], "reactive")
    texts = legend_texts(reactive)
    assert by_nav["reactive"].trap.any() and not (by_nav["reactive"].facing & ~by_nav["reactive"].trap).any()
    assert not any("memory" in t for t in texts) and any(t.startswith("trap") for t in texts)
    context = by_nav["context"]
    memory = (context.facing & ~context.trap).any()
    assert any("memory" in t for t in legend_texts(flow_figure(world, context, "context"))) == memory
    plt.close("all")


def test_flow_title_reads_as_a_sentence(flows):
    world, by_nav = flows
    s = by_nav["reactive"].summary()
    title = flow_title(world.name, "reactive", s)
    assert title == (f"fig5d, reactive navigator: {s['trap_cells']} trap cells in {s['trap_regions']} regions "
                     f"(of {s['cells']} cells)")
    assert flow_title("w", "context", {**s, "facing_cells": s["trap_cells"] + 3}).endswith(
        f"regions, 3 facing cells resolved by memory (of {s['cells']} cells)")


def test_gap_plot_names_its_half_line():
    rows = [(s, g / 10, min(1.0, g / 8)) for s in ("corrugated", "smooth") for g in range(1, 16)]
    fig = gap_figure(rows, {"corrugated": 0.6, "smooth": 0.5})
    [ax] = fig.axes
    half = [line for line in ax.get_lines() if list(line.get_ydata()) == [0.5, 0.5]]
    assert half and half[0].get_label().startswith("0.5: free in half the scans")
    assert half[0].get_label() in legend_texts(fig)
    plt.close(fig)


@pytest.fixture(scope="module")
def table2(tmp_path_factory):
    folder = tmp_path_factory.mktemp("plots")
    code = main(["paper", "--table", "2", "--quick", "--workers", "2", "--no-progress", "--json",
                 "--plots", str(folder), "--plot-format", "svg"])
    return code, folder


def test_paper_plots_draws_table_2_as_svg_bars(table2):
    code, folder = table2
    assert code == 0
    assert sorted(p.name for p in folder.iterdir()) == ["table2.svg"]
    assert is_format((folder / "table2.svg").read_bytes(), "svg")


def _table_doc():
    rows = [{"label": "RPROP", "paper_label": "RPROP", "runs": 10, "success_rate": 0.5, "collision_rate": 0.2,
             "failure_rate": 0.3, "success_count": 5, "collision_count": 2, "failure_count": 3,
             "undulations_per_1000": 40.0},
            {"label": "teacher", "paper_label": "", "runs": 10, "success_rate": 1.0, "collision_rate": 0.0,
             "failure_rate": 0.0, "success_count": 10, "collision_count": 0, "failure_count": 0,
             "undulations_per_1000": None}]
    return {"title": "Table 2", "rows": rows, "paper": [{"label": "RPROP", "runs": 100, "collision_rate": 0.0,
                                                          "success_rate": 0.56, "failure_rate": 0.44,
                                                          "undulations_per_1000": 44}]}


def test_table_bars_carry_wilson_intervals_and_the_papers_values():
    assert is_format(table_bars(_table_doc(), "pdf"), "pdf")
    success = bars_figure(_table_doc()).axes[1]
    widths = [round(p.get_width(), 4) for p in success.patches]
    assert widths[:2] == [0.5, 1.0] and widths[2] == 0.56  # ours, then the paper's beside them
    [caps] = [c for c in success.containers if getattr(c, "has_xerr", False)]
    segments = caps.lines[2][0].get_segments()
    lo, hi = wilson_interval(5, 10)
    assert segments[0][0][0] == pytest.approx(lo) and segments[0][1][0] == pytest.approx(hi)
    plt.close("all")


def test_table1_curves_one_line_per_method():
    rng = np.random.default_rng(0)
    x = rng.uniform(-1, 1, (40, 24))
    targets = np.exp(-0.5 * ((np.arange(12)[None, :] - np.argmax(x[:, :12], axis=1)[:, None]) / 0.5) ** 2)
    table = table1(seed=0, quick=True, data=from_arrays("reactive", x, targets, trajectory=np.arange(40)))
    fig = curves_figure(table)
    avg = fig.axes[0]
    assert [line.get_label() for line in avg.get_lines() if not line.get_label().startswith("_")] == [
        "BPEPOCH", "BPSTOCH", "RPROP"]
    rprop = [line for line in avg.get_lines() if line.get_label() == "RPROP"][0]
    assert list(rprop.get_xdata()) == [0, 1, 2, 5, 10, 20, 50, 100]
    assert rprop.get_ydata()[-1] == [r for r in table["rows"] if r["algo"] == "rprop"][0]["avg_error_pct"]
    plt.close(fig)
    for fmt in ("png", "svg", "pdf"):
        assert is_format(table1_curves(table, fmt), fmt)


def test_sonar_study_writes_its_figures_in_the_asked_format(tmp_path, capfd):
    assert main(["sonar", "study", "--trials", "1", "--sweep-step", "5", "--gap-step", "0.25",
                 "--plot-format", "pdf", "--out", str(tmp_path)]) == 0
    for name in ("sonar_width", "sonar_echo_loss", "sonar_gap"):
        assert is_format((tmp_path / f"{name}.pdf").read_bytes(), "pdf")
    assert not list(tmp_path.glob("*.png"))
