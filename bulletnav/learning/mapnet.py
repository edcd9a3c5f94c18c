"""The map net's base rows (issue 17, "a richer context"): the tricycle dataset, widened.

The map net (nets/weights.KIND_SHAPES "tricycle-map", 60-H-7) sees the 24
sonar ranges, 24 memory ranges read from its own sonar map
(navigators/memory.py) and the 12 context units. Its DAgger rows
(learning/dagger.py, labelled by the privileged expert) carry real memory
ranges: the navigator builds them as it drives. The generated demonstrations
it starts from (learning/data.py, 36 inputs) have no map; they get the
memory of a first look: the map holds what the sonar hears now, coded with
R_x = MEMORY_RANGE instead of the sonar's R_x (a range r <= R_x codes
r - R_x, as if the goal lay beyond both; free space codes MEMORY_RANGE).
These rows are 1 % of the final set (940 of ~80 000 for the oracle-taught
recipe); they shape only the first round's net.
"""
from __future__ import annotations

import numpy as np

from bulletnav.core.interfaces import N_SECTORS
from bulletnav.core.mapping.memory import MEMORY_RANGE
from bulletnav.core.params import MAX_RANGE
from bulletnav.nets.dataset import TrainingSet, arrays_hash

MAP_NET = "tricycle-map"
BASE_NET = {MAP_NET: "tricycle"}  # the generated dataset a widened kind starts from


def first_look(sonar_coded: np.ndarray, max_range: float = MAX_RANGE["tricycle"]) -> np.ndarray:
    """(N, 24) memory ranges coded as the map net is fed, from (N, 24) coded sonar ranges."""
    free = sonar_coded >= max_range
    return np.where(free, MEMORY_RANGE, sonar_coded + max_range - MEMORY_RANGE)


def widen(ts: TrainingSet, kind: str = MAP_NET) -> TrainingSet:
    """A tricycle training set as a map-net one: memory columns after the sonar ranges."""
    if BASE_NET.get(kind) != ts.kind:
        raise ValueError(f"widen: a {kind} set starts from a {BASE_NET.get(kind)} set, got {ts.kind}")
    x = ts.inputs
    wide = np.hstack([x[:, :N_SECTORS], first_look(x[:, :N_SECTORS], ts.info.get("max_range")
                                                   or MAX_RANGE["tricycle"]), x[:, N_SECTORS:]])
    info = dict(ts.info, source=ts.info.get("source", "") + " + first-look memory ranges")
    return TrainingSet(kind, wide, ts.targets, ts.trajectory,
                       arrays_hash({"inputs": wide, "targets": ts.targets}), info)
