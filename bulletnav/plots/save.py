"""A finished figure as the bytes of a PNG, SVG or PDF file, and closed.

The format is the caller's (the output file's extension, fileio.plot_format).
Metadata that would change from run to run (the creation date, the software
version string) is left out and SVG ids are salted with a constant, so the
same figure gives the same bytes. A figure over BUDGETS.image_pixels (its size
times its dpi) is refused before it is drawn: UserError, one line.
"""
from __future__ import annotations

import io

import matplotlib.pyplot as plt
from matplotlib.figure import Figure

from bulletnav.core.budgets import BUDGETS
from bulletnav.errors import UserError
from bulletnav.fileio import PLOT_FORMATS

_METADATA = {"png": {"Software": None}, "svg": {"Date": None, "Creator": None},
             "pdf": {"CreationDate": None, "Creator": None, "Producer": None}}
SVG_HASH_SALT = "bulletnav"  # fixed: SVG element ids are hashes salted with this


def figure_bytes(fig: Figure, fmt: str = "png", **savefig) -> bytes:
    """Save `fig` in `fmt` (one of PLOT_FORMATS) and close it."""
    if fmt not in PLOT_FORMATS:
        plt.close(fig)
        raise ValueError(f"figure format must be one of {PLOT_FORMATS}: {fmt!r}")
    width, height = fig.get_size_inches() * fig.dpi
    problem = BUDGETS.image_pixels.problem(f"a {width:.0f} x {height:.0f} picture has", width * height,
                                           "draw a smaller figure or at a lower dpi")
    if problem is not None:
        plt.close(fig)
        raise UserError(problem)
    buf = io.BytesIO()
    try:
        with plt.rc_context({"svg.hashsalt": SVG_HASH_SALT, "svg.fonttype": "path"}):
            fig.savefig(buf, format=fmt, metadata=_METADATA[fmt], **savefig)
    finally:
        plt.close(fig)
    return buf.getvalue()
