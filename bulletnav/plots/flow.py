"""Lines of motion (Fig. 6) drawn over the world: a quiver of unit directions,
trap cells shaded red, facing cells that the navigator's memory resolves in
amber (studies/flow.py defines both), start and goal marked. One inch per metre
up to MAX_DRAWING_INCHES, then scaled down as `world show` draws (a 100 m arena
gave an 11264 x 11088 picture of 674 MB before).

render_flow(world, flow, navigator, fmt) -> the bytes of a PNG, SVG or PDF file.
The legend names only what the picture shows: a reactive net has no memory,
so every facing pair is a trap and no amber cell is drawn or listed.
"""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.artist import Artist
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch, Polygon, Rectangle

from bulletnav.core.world.model import World
from bulletnav.plots.save import figure_bytes
from bulletnav.plots.world import SURFACE_COLOUR, SURFACE_EDGE, drawing_unit

TRAP_COLOUR, FACING_COLOUR = "#e8413c", "#f2b134"


def _objects(ax, world: World) -> None:
    for b in world.all_boxes():
        ax.add_patch(Polygon(b.corners(), closed=True, facecolor=SURFACE_COLOUR[b.surface],
                             edgecolor=SURFACE_EDGE[b.surface], lw=1.0, zorder=2))
    for c in world.cylinders:
        ax.add_patch(Circle(c.center, c.radius, facecolor=SURFACE_COLOUR[c.surface],
                            edgecolor=SURFACE_EDGE[c.surface], lw=1.0, zorder=2))


def _cells(ax, flow, mask, spacing: float, colour: str) -> None:
    for j, i in zip(*np.nonzero(mask), strict=False):
        ax.add_patch(Rectangle((flow.xs[i] - spacing / 2, flow.ys[j] - spacing / 2), spacing, spacing,
                               facecolor=colour, alpha=0.35, lw=0, zorder=1))


def flow_title(world_name: str, navigator: str, summary: dict) -> str:
    """One sentence: where, whose flow, and what it holds."""
    facing = summary["facing_cells"] - summary["trap_cells"]
    memory = f", {facing} facing cells resolved by memory" if facing > 0 else ""
    return (f"{world_name}, {navigator} navigator: {summary['trap_cells']} trap cells in "
            f"{summary['trap_regions']} regions{memory} (of {summary['cells']} cells)")


def _legend(ax, flow) -> None:
    handles: list[Artist] = []
    if flow.trap.any():
        handles.append(Patch(facecolor=TRAP_COLOUR, alpha=0.35,
                             label="trap: flows face each other\nand the robot turns back"))
    if (flow.facing & ~flow.trap).any():
        handles.append(Patch(facecolor=FACING_COLOUR, alpha=0.35,
                             label="flows face each other,\nresolved by memory"))
    handles += [Line2D([], [], marker="o", ls="", mfc="white", mec="black", label="start S"),
                Line2D([], [], marker="*", ms=12, ls="", mfc="gold", mec="black", label="goal G")]
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)


def render_flow(world: World, flow, navigator: str = "", dpi: int = 110, fmt: str = "png") -> bytes:
    """The flow (studies/flow.Flow) drawn, as the bytes of a `fmt` file (png, svg, pdf)."""
    return figure_bytes(flow_figure(world, flow, navigator, dpi), fmt)


def flow_figure(world: World, flow, navigator: str = "", dpi: int = 110):
    """The flow's matplotlib figure (the caller saves and closes it)."""
    spacing = float(flow.xs[1] - flow.xs[0]) if len(flow.xs) > 1 else 1.0
    gx, gy = np.meshgrid(flow.xs, flow.ys)
    ok = np.isfinite(flow.direction)
    unit = drawing_unit(world.arena)  # [m per inch], as `world show` draws
    fig, ax = plt.subplots(figsize=(2.4 + world.arena[0] / unit, 0.8 + world.arena[1] / unit), dpi=dpi)
    try:
        ax.add_patch(Rectangle((0, 0), *world.arena, fill=False, ls="--", lw=1.0, ec="black"))
        _cells(ax, flow, flow.facing & ~flow.trap, spacing, FACING_COLOUR)
        _cells(ax, flow, flow.trap, spacing, TRAP_COLOUR)
        _objects(ax, world)
        ax.quiver(gx[ok], gy[ok], np.cos(flow.direction[ok]), np.sin(flow.direction[ok]),
                  np.where(flow.trap[ok], 1.0, 0.0), cmap="coolwarm", clim=(0, 1), angles="xy",
                  scale_units="xy", scale=1.0 / (0.8 * spacing), width=0.0025, zorder=3)
        ax.plot(*flow.start, "o", ms=8, mfc="white", mec="black", zorder=5)
        ax.plot(*flow.goal, "*", ms=15, mfc="gold", mec="black", zorder=5)
        ax.set_title(flow_title(world.name, navigator or "the", flow.summary()), fontsize=10)
        _legend(ax, flow)
        ax.set_xlim(-0.2, world.arena[0] + 0.2)
        ax.set_ylim(-0.2, world.arena[1] + 0.2)
        ax.set_aspect("equal")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        fig.tight_layout()
    except BaseException:
        plt.close(fig)
        raise
    return fig
