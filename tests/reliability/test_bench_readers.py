"""bench/run_all.py reads the figures off each bench script's printed table: these are
lines the scripts really printed (2026-12-14), so a format change shows up here."""
import importlib.util
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
_spec = importlib.util.spec_from_file_location("run_all", ROOT / "bench" / "run_all.py")
run_all = importlib.util.module_from_spec(_spec)
sys.modules["run_all"] = run_all  # dataclasses look their module up there
_spec.loader.exec_module(run_all)

SONAR = """what                                       rays   wall ms    cpu ms
realistic scan, analytic (no rays)          360     1.126     0.746
realistic scan, PyBullet rayTestBatch       360     2.470     1.634
ideal scan, analytic (no rays)             1440     0.474     0.264
ideal scan, PyBullet rayTestBatch          1440     8.901     5.908
oracle sector_min_ranges                     24     0.276     0.182
1440 level rays, cast_2d                   1440     4.859     3.243
"""
ROBOT = """ physics dt iters  steps/s cpu  steps/s wall  r err 15  r err 45  spread 45  on: r err 15    drift 0/45
      1/240    50          137            65    -0.02%    +0.09%      0.28%        +0.01%   0.108/0.108
       1/30    50          803           397    -0.12%    +0.03%      0.09%        -0.13%   0.108/0.108  <- default
  kinematic               5032          2419
"""
TRAIN = """| what | measured | target |
| --- | --- | --- |
| 4000 RPROP iterations, 24-6-12, 280 patterns, lean loop | 0.82 s | <= 2 s |
| same, stock torch.optim.Rprop loop | 5.62 s | (reference) |
| forward pass 24-6-12 (numpy) | 10.6 us | <= 20 us |
| whole navigator step, context (transform, context, net, decode) | 79.5 us | (for reference) |
"""
CAMPAIGN = """| campaign | workers | runs | wall s | runs/s | cpu s | target s | success % |
| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |
| 100 point runs (context) | 2 | 100 | 6.9 | 14.48 | 2.5 | 15 | 31 |
"""
RECORD = ("38 lab episodes (context) in-process, cpu time: 17.24 s for 3578 steps (4.36 ms/step without "
          "the recorder); recorder 1.65 s = 43 ms/episode, 0.460 ms/step: +10.6 % over not recording\n")
DATA = "total                     14.25   25.81  (target < 30 s, sensor bullet)\n"


def _values(rows):
    return [(r.group, r.what, r.value) for r in rows]


def test_each_reader_takes_the_figures_it_should():
    assert _values(run_all.sonar_rows(SONAR)) == [
        ("scan cost", "realistic scan, analytic (no rays) (360 rays)", "0.746 ms cpu, 1.126 ms wall"),
        ("scan cost", "realistic scan, PyBullet rayTestBatch (360 rays)", "1.634 ms cpu, 2.470 ms wall"),
        ("scan cost", "ideal scan, analytic (no rays) (1440 rays)", "0.264 ms cpu, 0.474 ms wall"),
        ("scan cost", "ideal scan, PyBullet rayTestBatch (1440 rays)", "5.908 ms cpu, 8.901 ms wall"),
        ("scan cost", "oracle sector_min_ranges (24 sectors)", "0.182 ms cpu, 0.276 ms wall")]
    assert _values(run_all.robot_rows(ROBOT)) == [
        ("control steps/s", "tricycle in PyBullet (physics 1/30 s, 50 iterations)", "803 cpu, 397 wall"),
        ("control steps/s", "kinematic tricycle", "5032 cpu, 2419 wall")]
    train = _values(run_all.train_rows(TRAIN))
    assert train[0][2] == "0.205 ms (0.82 s / 4000)" and train[1][2] == "1.405 ms (5.62 s / 4000)"
    assert train[2] == ("net forward pass", "24-6-12 (numpy)", "10.6 us")
    assert train[3][0] == "navigator step" and train[3][2] == "79.5 us"
    assert _values(run_all.campaign_rows(CAMPAIGN)) == [
        ("campaign runs/s", "100 point runs (context), 2 worker(s)",
         "14.48 runs/s (6.9 s wall, 2.5 s cpu serial)")]
    assert _values(run_all.record_rows(RECORD)) == [
        ("recording overhead", "38 lab episodes, cpu time", "+10.6 % (0.460 ms/step, 43 ms/episode)")]
    assert _values(run_all.data_rows(DATA))[0][2] == "14.25 s cpu, 25.81 s wall"


def test_unknown_output_gives_no_rows():
    for reader in (run_all.sonar_rows, run_all.robot_rows, run_all.train_rows, run_all.campaign_rows,
                   run_all.record_rows, run_all.data_rows):
        assert reader("something else entirely\n| a | b |\n") == []


def test_markdown_names_the_machine():
    info = {**run_all.machine(), "quick": False}
    text = run_all.markdown(run_all.sonar_rows(SONAR), info)
    assert info["cpu"] in text and f"{info['cores']} cores" in text
    assert text.count("\n| scan cost |") == 5


GYM = """| env | num_envs x steps | first reset cpu s | env-steps/s | episodes ended |
| --- | ---: | ---: | ---: | ---: |
| vector_entry_point | 64 x 200 | 0.00 | 68,532 | 242 |
| sync | 8 x 100 | 0.00 | 3,144 | 23 |
ratio native / sync: 21.8x
"""


def test_the_gym_reader_takes_both_rates_and_the_ratio():
    assert _values(run_all.gym_rows(GYM)) == [
        ("Gym env-steps/s", "random worlds, vector_entry_point, 64 x 200", "68,532 cpu"),
        ("Gym env-steps/s", "random worlds, sync, 8 x 100", "3,144 cpu"),
        ("Gym env-steps/s", "native (64 envs) / SyncVectorEnv (8 envs)", "21.8x")]
    assert run_all.gym_rows("something else entirely\n| a | b |\n") == []
