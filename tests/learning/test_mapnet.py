"""The map net (60-H-7): base rows widened with first-look memory ranges, mirror images of
both range blocks, a map net driven by the tricycle navigator, and one deterministic round."""
import dataclasses
import math

import numpy as np
import pytest

from bulletnav.core import representation as rep
from bulletnav.core.geometry import Pose2
from bulletnav.core.interfaces import Observation
from bulletnav.core.mapping.memory import MEMORY_RANGE
from bulletnav.core.world.model import Task
from bulletnav.learning import dagger as agg
from bulletnav.learning.mapnet import first_look, widen
from bulletnav.learning.training import TrainRequest, initial_net
from bulletnav.navigators.neural import TricycleNetNavigator
from bulletnav.nets.dataset import from_arrays
from bulletnav.nets.weights import save_weights


def _base(n=20, seed=0):
    rng = np.random.default_rng(seed)
    ranges = np.where(rng.uniform(0, 1, (n, 24)) < 0.5, 1.5, rng.uniform(-1.5, 0, (n, 24)))
    return from_arrays("tricycle", ranges, rep.encode_steer(0.0)[None].repeat(n, 0),
                       rng.uniform(0, 1, (n, 12)), np.repeat([0, 1], n // 2), {"max_range": 1.5})


def test_first_look_recodes_the_sonar_with_the_memory_range():
    coded = np.array([[1.5, -0.5, 0.0]])  # free; an echo 0.5 m short of R_x; one at R_x
    assert np.allclose(first_look(coded), [[MEMORY_RANGE, 1.0 - MEMORY_RANGE, 1.5 - MEMORY_RANGE]])


def test_widen_puts_memory_between_sonar_and_context():
    base = _base()
    wide = widen(base)
    assert wide.kind == "tricycle-map" and wide.inputs.shape == (20, 60)
    assert np.array_equal(wide.inputs[:, :24], base.inputs[:, :24])
    assert np.array_equal(wide.inputs[:, 48:], base.inputs[:, 24:])
    assert np.array_equal(wide.targets, base.targets) and wide.sha256 != base.sha256
    with pytest.raises(ValueError, match="starts from a tricycle set"):
        widen(wide)


def test_mirror_images_flip_both_range_blocks():
    x = np.arange(60, dtype=float)[None]
    mx, mt = agg.mirrored("tricycle-map", x, np.eye(7)[[1]])
    assert np.array_equal(mx[1, :24], x[0, 23::-1]) and np.array_equal(mx[1, 24:48], x[0, 47:23:-1])
    assert np.array_equal(mx[1, 48:], rep.mirror_context(x[0, 48:])) and np.argmax(mt[1]) == 5


def test_the_map_net_needs_the_privileged_expert():
    with pytest.raises(ValueError, match="--expert oracle"):
        TrainRequest("tricycle-map", "rprop", 5, aggregate=1)
    assert TrainRequest("tricycle-map", "rprop", 5, aggregate=1, expert="oracle").spec.n_in == 60


def test_the_tricycle_navigator_feeds_a_map_net_its_memory(tmp_path):
    path = tmp_path / "map.safetensors"
    save_weights(path, initial_net("tricycle-map", 6, 0))
    nav = TricycleNetNavigator(model=str(path))
    nav.reset(Task((0.0, 0.0, 0.0), (4.0, 0.0)))
    ranges = np.full(24, np.inf)
    ranges[0] = 2.0  # an echo at 2 m towards the goal: beyond the sonar's R_x, within memory's
    for _ in range(2):
        nav.decide(Observation(ranges, 4.0, 0.0, Pose2(0.0, 0.0, 0.0), (4.0, 0.0)))
    x = nav.last_inputs
    assert x.shape == (60,) and np.all(x[:24] == 1.5) and x[24] < 0 and np.all(x[25:48] == MEMORY_RANGE)
    assert math.isclose(x[24], nav.memory.last_ranges[0] - MEMORY_RANGE)
    nav.reset(Task((0.0, 0.0, 0.0), (4.0, 0.0)))
    assert nav.memory.grid is None


def test_one_small_map_round_gives_the_same_rows_twice(monkeypatch):
    world = agg.aggregation_worlds("tricycle", 3, n_worlds=1, n_orderly=0)[0]
    world = dataclasses.replace(world, tasks=world.tasks[:1])
    monkeypatch.setattr(agg, "oracle_worlds", lambda seed: [world])
    base = widen(_base())
    req = TrainRequest("tricycle-map", "rprop", 5, seed=0, aggregate=1, expert="oracle")
    runs = [agg.aggregate_train(req, base, initial_net("tricycle-map", 18, 0), 1) for _ in range(2)]
    (result, ts, history), again = runs
    assert again[1].sha256 == ts.sha256 and np.array_equal(again[0].net.w1, result.net.w1)
    assert ts.inputs.shape[1] == 60 and ts.patterns > 20 and history[0]["runs"] == 1
    memory = ts.inputs[20:, 24:48]
    assert np.any(memory < MEMORY_RANGE)  # the driven rows carry what the map holds
