"""tools/lab_routes.py: the same-route test (sides of every object) and the Hausdorff distance."""
import importlib.util
from pathlib import Path

import numpy as np
import pytest

from bulletnav.core.world.model import Box, Cylinder, Task, World
from bulletnav.runner.jobs import Job
from bulletnav.runner.options import EpisodeOptions

TOOL = Path(__file__).resolve().parents[2] / "tools" / "lab_routes.py"
_SPEC = importlib.util.spec_from_file_location("lab_routes", TOOL)
lab_routes = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(lab_routes)
hausdorff, route_job, same_route = lab_routes.hausdorff, lab_routes.route_job, lab_routes.same_route

WORLD = World("r", (8.0, 6.0), (Box((4.0, 3.0), (1.0, 1.0, 0.6)),), (Cylinder((6.0, 1.5), 0.2, 0.6),),
              (Task((1.0, 3.0, 0.0), (7.0, 3.0)),))
ABOVE = [(1.0, 3.0), (4.0, 4.2), (7.0, 3.0)]
ABOVE_WIDER = [(1.0, 3.0), (3.0, 4.5), (5.0, 4.5), (7.0, 3.1)]
BELOW = [(1.0, 3.0), (4.0, 1.8), (7.0, 3.0)]  # the box on the other side (the cylinder too)


def test_routes_passing_every_object_on_the_same_side_are_the_same_route():
    assert same_route(WORLD, ABOVE, ABOVE_WIDER)
    assert not same_route(WORLD, ABOVE, BELOW)
    assert same_route(WORLD, ABOVE, ABOVE)


def test_hausdorff_distance():
    assert hausdorff(ABOVE, ABOVE) == 0.0
    assert hausdorff([(0, 0), (1, 0)], [(0, 0.5), (1, 0.5), (2, 0.5)]) == pytest.approx(np.hypot(1, 0.5))


def test_route_job_returns_the_true_path():
    opts = EpisodeOptions(navigator="teacher", robot="tricycle", dynamics="kinematic", sonar="ideal",
                          pose="truth", max_steps=20).resolved()
    row = route_job(Job(WORLD, 0, opts))
    assert row["path"][0] == [1.0, 3.0] and len(row["path"]) == row["steps"] + 1
