"""prune_suite on a 3-task fake suite: the removed rows, the kept bytes, the refusals."""
import pytest

from bulletnav.studies.suite_prune import LAB_SETTING, PruneRefused, prune_suite, removal_counts

HEADER = "world,task,family,tier,file,shortest_path_m,difficulty"
A0 = "a,0,rooms,1,a.toml,4.5,0.3"
A1 = "a,1,rooms,1,a.toml,5,0.4"
B0 = "b,0,u-cups,3,b.toml,7.25,0.8"
SUITE = "\n".join([HEADER, A0, A1, B0]) + "\n"


def run(world, task, outcome, **options):
    return {"world": world, "task": task, "outcome": outcome, "options": {**LAB_SETTING, "seed": 0, **options}}


RUNS = [run("a", 0, "success"), run("a", 1, "collision"), run("b", 0, "failure")]


def test_the_runs_that_failed_are_removed_and_their_world_dropped():
    p = prune_suite(SUITE, "", RUNS)
    assert p.suite_csv == f"{HEADER}\n{A0}\n"
    assert p.infeasible_csv == f"{HEADER},outcome\n{A1},collision\n{B0},failure\n"
    assert p.kept == 1 and p.dropped_files == ("b.toml",)  # a.toml still holds task 0
    assert [(r["world"], r["task"], r["outcome"]) for r in p.removed] == [("a", "1", "collision"),
                                                                          ("b", "0", "failure")]
    assert p.removed[0]["shortest_path_m"] == "5" and "" not in p.removed[0]
    assert removal_counts(p.removed) == "1 collision, 1 failure"
    assert removal_counts([*p.removed, *p.removed]) == "2 collisions, 2 failures"


def test_pruning_twice_changes_nothing():
    once = prune_suite(SUITE, "", RUNS)
    twice = prune_suite(once.suite_csv, once.infeasible_csv, RUNS)
    assert (twice.suite_csv, twice.infeasible_csv) == (once.suite_csv, once.infeasible_csv)
    assert twice.removed == () and twice.kept == 1 and twice.dropped_files == ("b.toml",)


def test_a_task_back_in_suite_csv_is_judged_anew():
    once = prune_suite(SUITE, "", RUNS)
    again = prune_suite(SUITE, once.infeasible_csv, [run("a", 0, "success"), run("a", 1, "success"), RUNS[2]])
    assert again.suite_csv == f"{HEADER}\n{A0}\n{A1}\n" and again.infeasible_csv == f"{HEADER},outcome\n{B0},failure\n"


def test_all_success_keeps_every_byte_and_an_empty_record():
    p = prune_suite(SUITE, "", [run("a", 0, "success"), run("a", 1, "success"), run("b", 0, "success")])
    assert p.suite_csv == SUITE and p.infeasible_csv == f"{HEADER},outcome\n" and p.dropped_files == ()


def test_a_task_with_several_runs_goes_when_any_did_not_succeed():
    runs = [*RUNS, run("a", 0, "failure"), run("b", 0, "success")]  # a second seed
    p = prune_suite(SUITE, "", runs)
    assert p.kept == 0 and [r["outcome"] for r in p.removed] == ["failure", "collision", "failure"]
    assert p.dropped_files == ("a.toml", "b.toml")


@pytest.mark.parametrize("key, value", [("navigator", "vfh"), ("robot", "point"), ("dynamics", "kinematic"),
                                        ("slip", False), ("sonar", "ideal"), ("pose", "truth")])
def test_runs_of_another_navigator_or_setting_are_refused(key, value):
    with pytest.raises(PruneRefused, match=f"options.{key} is {value!r}"):
        prune_suite(SUITE, "", [*RUNS[:2], run("b", 0, "success", **{key: value})])


def test_a_task_without_a_finished_run_is_refused():
    errored = {"world": "b", "task": 0, "outcome": "error", "error": "boom"}
    for runs in (RUNS[:2], [*RUNS[:2], errored]):
        with pytest.raises(PruneRefused, match="world b task 0 of suite.csv .1 of 3 tasks"):
            prune_suite(SUITE, "", runs)
    with pytest.raises(PruneRefused, match="no options"):
        prune_suite(SUITE, "", [{"world": "a", "task": 0, "outcome": "success"}])


def test_an_infeasible_csv_of_other_columns_is_refused():
    with pytest.raises(PruneRefused, match="infeasible.csv: its columns"):
        prune_suite(SUITE, "world,task,outcome\na,1,collision\n", RUNS)
