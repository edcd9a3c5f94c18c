"""A world drawn top-down: arena, walls, objects by surface, tasks as arrows.

A mesh obstacle shows twice: its whole footprint (the triangles seen from above)
pale, and its outline at the sonar plane, what collisions and the 2D sonar
meet (a table's legs), in the colour of its surface.

render_world(world, fmt) -> the bytes of a PNG, SVG or PDF file.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING, cast

import matplotlib.pyplot as plt
from matplotlib.collections import PolyCollection
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch, Polygon, Rectangle

from bulletnav.core.world.model import World
from bulletnav.plots.save import figure_bytes

if TYPE_CHECKING:
    from matplotlib.artist import Artist
    from matplotlib.colors import ListedColormap

SURFACE_COLOUR = {"corrugated": "#c9a26b", "smooth": "#8fb3d9"}  # cardboard brown, steel blue
SURFACE_EDGE = {"corrugated": "#6b4f2a", "smooth": "#2f5f8f"}
HEADING_TICK = 0.45  # [m] length of the start-heading arrow (at 1 inch per metre)
# [in] longest side of the drawing area: 1 inch per metre up to 12 m, then scaled down,
# so that a 1 km arena gives a picture of normal size (1e3 inches at 110 dpi would not fit in memory)
MAX_DRAWING_INCHES = 12.0


def _objects(ax, world: World) -> None:
    """Boxes, cylinders, walls. add_artist, not add_patch: the axis limits are set by
    render_world, and add_patch's data-limit update took 1.8 s for 2,000 objects."""
    for b in world.boxes:
        ax.add_artist(Polygon(b.corners(), closed=True, facecolor=SURFACE_COLOUR[b.surface],
                             edgecolor=SURFACE_EDGE[b.surface], hatch="|||" if b.surface == "corrugated"
                             else None, linewidth=1.0, zorder=2))
    for c in world.cylinders:
        ax.add_artist(Circle(c.center, c.radius, facecolor=SURFACE_COLOUR[c.surface],
                            edgecolor=SURFACE_EDGE[c.surface], hatch="|||" if c.surface == "corrugated"
                            else None, linewidth=1.0, zorder=2))
    for w in world.wall_boxes():
        ax.add_artist(Polygon(w.corners(), closed=True, facecolor="#555555", edgecolor="#333333", zorder=2))
    for m in world.meshes:
        ax.add_collection(PolyCollection(list(m.vertices[m.faces][:, :, :2]), facecolors=SURFACE_COLOUR[m.surface],
                                         edgecolors="none", alpha=0.25, zorder=1.5), autolim=False)
        for loop in m.outline:
            ax.add_artist(Polygon(loop, closed=True, facecolor=SURFACE_COLOUR[m.surface],
                                 edgecolor=SURFACE_EDGE[m.surface], linewidth=1.0, zorder=2))


def _tasks(ax, world: World, unit: float) -> None:
    """Start arrows, goals and indices; unit = metres per inch of the drawing."""
    colours = cast("tuple[tuple[float, float, float], ...]", cast("ListedColormap", plt.get_cmap("tab10")).colors)
    for i, t in enumerate(world.tasks):
        col = colours[i % len(colours)]
        (sx, sy, h), (gx, gy) = t.start, t.goal
        ax.annotate("", xy=(gx, gy), xytext=(sx, sy), zorder=4,
                    arrowprops=dict(arrowstyle="-|>", color=col, lw=1.4, alpha=0.75,
                                    shrinkA=0, shrinkB=4, mutation_scale=14))
        tick = HEADING_TICK * unit
        ax.annotate("", xy=(sx + tick * math.cos(h), sy + tick * math.sin(h)),
                    xytext=(sx, sy), zorder=5,
                    arrowprops=dict(arrowstyle="-|>", color="black", lw=1.8, shrinkA=0, shrinkB=0,
                                    mutation_scale=10))
        ax.plot(sx, sy, "o", ms=7, mfc=col, mec="black", zorder=6)
        ax.plot(gx, gy, "*", ms=12, mfc=col, mec="black", zorder=6)
        # index beside the start, on the side away from the heading tick
        ox, oy = -0.22 * unit * math.cos(h), -0.22 * unit * math.sin(h)
        ax.text(sx + ox, sy + oy, str(i), fontsize=9, fontweight="bold", ha="center", va="center",
                zorder=7, bbox=dict(boxstyle="round,pad=0.15", fc="white", ec=col, lw=1.0))


def _legend(ax, world: World) -> None:
    handles: list[Artist] = [Patch(facecolor=SURFACE_COLOUR[s], edgecolor=SURFACE_EDGE[s],
                     hatch="|||" if s == "corrugated" else None, label=s) for s in ("corrugated", "smooth")]
    if world.walls:
        handles.append(Patch(facecolor="#555555", label="wall (smooth)"))
    if world.meshes:
        handles.append(Patch(facecolor=SURFACE_COLOUR["corrugated"], alpha=0.25, label="mesh: footprint"))
    handles += [Line2D([], [], marker="o", ls="", mfc="white", mec="black", label="start (arrow: heading)"),
                Line2D([], [], marker="*", ms=11, ls="", mfc="white", mec="black", label="goal")]
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=9, frameon=False)


def _title(world: World) -> str:
    meshes = f"{len(world.meshes)} meshes, " if world.meshes else ""
    return (f"{world.name}: {len(world.boxes)} boxes, {len(world.cylinders)} cylinders, {meshes}"
            f"{len(world.tasks)} tasks")


def drawing_unit(arena: tuple[float, float]) -> float:
    """[m per inch] of a top-down drawing: 1 up to MAX_DRAWING_INCHES, then the arena's longest side
    fills that many inches."""
    return max(1.0, max(arena) / MAX_DRAWING_INCHES)


def render_world(world: World, dpi: int = 110, fmt: str = "png") -> bytes:
    """The world drawn, as the bytes of a `fmt` file (png, svg, pdf)."""
    ax_x, ax_y = world.arena
    unit = drawing_unit(world.arena)
    fig, ax = plt.subplots(figsize=(2.0 + ax_x / unit, 0.6 + ax_y / unit), dpi=dpi)
    try:
        ax.add_patch(Rectangle((0, 0), ax_x, ax_y, fill=False, ls="--", lw=1.2, ec="black", zorder=1))
        _objects(ax, world)
        _tasks(ax, world, unit)
        _legend(ax, world)
        pad = 0.3 * unit
        ax.set_xlim(-pad, ax_x + pad)
        ax.set_ylim(-pad, ax_y + pad)
        ax.set_aspect("equal")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.grid(True, lw=0.4, alpha=0.4)
        ax.set_title(_title(world), fontsize=11)
        fig.tight_layout()
    except BaseException:
        plt.close(fig)
        raise
    return figure_bytes(fig, fmt, bbox_inches="tight")
