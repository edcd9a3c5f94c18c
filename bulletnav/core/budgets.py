"""Resource budgets: how much work an input may ask for, checked before the work starts.

Every file check (docs/reliability.md) bounds what a file may say; these bound
what it makes the program do. Each is a count in its unit with the reason it
is that size (measured at the edge: docs/reliability.md "Resource budgets").
A path over its budget refuses with one line naming the count, the budget and
what to do (Budget.check raises UserError: exit 2, nothing started or written),
or it scales its work to fit (world metrics coarsens its cell, a picture its
inches per metre).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from bulletnav.errors import UserError


@dataclass(frozen=True)
class Budget:
    """At most `limit` `unit` for `work`; `reason` says what the edge costs."""
    work: str  # what is bounded: "world metrics", "the grid navigator's map"
    limit: int  # [unit] the largest amount admitted
    unit: str  # "cells", "pixels", "triangles"
    reason: str  # what the limit costs at its edge (memory, time), as measured

    def __post_init__(self) -> None:
        if not (self.limit > 0 and self.work and self.unit and self.reason):
            raise ValueError(f"a Budget needs limit > 0, work, unit and reason: {self}")

    def fits(self, amount: float) -> bool:
        return math.isfinite(amount) and amount <= self.limit

    def problem(self, what: str, amount: float, advice: str) -> str | None:
        """None if `amount` fits, else `what N unit; the budget of work is LIMIT unit
        (reason): advice` (`what` ends in its verb: "arena 1000 x 1000 m at 0.1 m cells is")."""
        if self.fits(amount):
            return None
        shown = f"{amount:,.0f}" if math.isfinite(amount) else "too many"
        return (f"{what} {shown} {self.unit}; the budget of {self.work} is "
                f"{self.limit:,} {self.unit} ({self.reason}): {advice}")

    def check(self, what: str, amount: float, advice: str) -> None:
        """Raise UserError(problem) when `amount` is over the budget."""
        text = self.problem(what, amount, advice)
        if text is not None:
            raise UserError(text)


@dataclass(frozen=True)
class Budgets:
    """The budgets, each defined once (docs/reliability.md "Resource budgets")."""
    metrics_cells: Budget = Budget("a C-space grid", 4_000_000, "cells",
                                   "about 0.5 GB and 20 s at the edge")
    metrics_pairs: Budget = Budget("a C-space grid", 500_000_000, "cell-shape pairs",
                                   "each cell's clearance to each shape part: about 60 s at the edge")
    map_cells: Budget = Budget("a sonar-map navigator's grid", 500_000, "cells",
                               "about 230 MB and 0.75 s a step at the edge")
    flow_cells: Budget = Budget("flow", 40_000, "cells", "a navigator decision each: about 40 s and 230 MB at the edge")
    image_pixels: Budget = Budget("a picture", 25_000_000, "pixels", "an RGBA canvas: about 175 MB and 6 s at the edge")
    world_triangles: Budget = Budget("a world's meshes", 320_000, "triangles in all",
                                     "about 460 MB, 13 s to load and 0.6 s a step at the edge")
    world_mesh_bytes: Budget = Budget("a world's mesh files", 100_000_000, "bytes in all",
                                      "each read and parsed once: 67 MB took 9.8 s and 240 MB")


BUDGETS = Budgets()
