"""The navigator registry: one entry per (name, robot kind), refused twice, and the one
source of the options' names, the point steps and every --navigator choice."""
import pytest

from bulletnav.cli import build_parser
from bulletnav.core.params import CONTEXT_STEP, REACTIVE_STEP
from bulletnav.navigators import registry
from bulletnav.navigators.classical import GoalNavigator
from bulletnav.navigators.registry import (
    build_navigator,
    loads_weights,
    navigator_names,
    point_step,
    register_navigator,
    registration,
    registrations,
)
from bulletnav.runner import options


@pytest.fixture
def scratch_registry(monkeypatch):
    """A copy of the registry that the test may add to."""
    monkeypatch.setattr(registry, "_REGISTRY", dict(registry._REGISTRY))


class _Still:
    def __init__(self, robot_kind: str = "point", step: float = 0.1) -> None:
        self.robot_kind, self.step = robot_kind, step


def test_a_name_is_refused_twice_for_one_robot(scratch_registry):
    register_navigator("still", robots=("point",), takes=("step",))(_Still)
    with pytest.raises(ValueError, match="'still' for the point robot is already registered"):
        register_navigator("still", robots=("point",), takes=("step",))(_Still)
    with pytest.raises(ValueError, match="'vfh' for the tricycle robot is already registered"):
        register_navigator("vfh", robots=("tricycle",), takes=())(_Still)
    register_navigator("still", robots=("tricycle",), takes=("robot_kind",))(_Still)  # other kind: fine
    assert navigator_names()[-1] == "still" and point_step("still") == 0.1


def test_a_refused_registration_leaves_the_registry_as_it_was(scratch_registry):
    before = registrations()
    with pytest.raises(ValueError):
        register_navigator("vfh", robots=("point",), takes=())(_Still)
    with pytest.raises(TypeError, match="no argument 'model'"):
        register_navigator("still", robots=("point",), takes=("model",))(_Still)
    with pytest.raises(ValueError, match="robot kind"):
        register_navigator("still", robots=("boat",), takes=())(_Still)
    assert registrations() == before


def _navigator_choices(argv):
    parser = build_parser()
    for name in argv:
        sub = next(a for a in parser._actions if isinstance(a.choices, dict) and name in a.choices)
        parser = sub.choices[name]
    text = next(a.help for a in parser._actions if "--navigator" in a.option_strings)
    return tuple(text.split("one of ", 1)[1].split(" (default", 1)[0].split(", "))  # cli add_navigator


def test_every_registered_name_is_a_cli_choice_in_the_old_order():  # a module:Class is one too
    assert navigator_names() == ("reactive", "context", "teacher", "goal", "potential", "vfh", "grid", "oracle",
                                 "shielded")
    for command in ("run", "eval"):
        assert _navigator_choices([command]) == ("context", "reactive", "teacher", "goal", "potential", "vfh",
                                                 "grid", "oracle", "shielded")
    # the flow has no episode to grant the privileged oracle its map
    assert _navigator_choices(["flow"]) == ("reactive", "context", "teacher", "goal", "potential", "vfh", "grid")
    assert _navigator_choices(["study", "surfaces"]) == ("context", "teacher", "goal", "potential", "vfh", "grid",
                                                         "oracle", "shielded")
    assert _navigator_choices(["lab"]) == ("context", "teacher", "goal", "potential", "vfh", "grid", "oracle",
                                           "shielded")
    assert set(_navigator_choices(["run"])) == set(navigator_names()) == set(options.NAVIGATORS)
    assert set(_navigator_choices(["flow"])) == set(navigator_names("point", privileged=False))
    assert set(_navigator_choices(["study", "surfaces"])) == set(navigator_names("tricycle"))


def test_the_point_steps_are_the_papers():
    assert point_step("reactive") == REACTIVE_STEP
    assert {point_step(n) for n in navigator_names("point") if n != "reactive"} == {CONTEXT_STEP}
    assert options.EpisodeOptions(navigator="reactive", robot="point").resolved().step == 0.06


@pytest.mark.parametrize("entry", registrations(), ids=lambda e: f"{e.name}-{e.robot}")
def test_every_registration_builds_from_episode_options(entry):
    opts = options.EpisodeOptions(navigator=entry.name, robot=entry.robot, speed=0.25).resolved()
    nav = build_navigator(opts)
    assert type(nav) is entry.cls and nav.robot_kind == entry.robot
    if entry.robot == "point":
        assert nav.step == entry.point_step
    elif hasattr(nav, "speed"):
        assert nav.speed == 0.25
    assert loads_weights(entry.name, entry.robot) == (entry.name in ("reactive", "context", "shielded"))


def test_unknown_combinations_are_value_errors():
    with pytest.raises(ValueError, match="no navigator 'reactive' for the tricycle robot"):
        registration("reactive", "tricycle")
    assert registration("goal", "tricycle").cls is GoalNavigator
