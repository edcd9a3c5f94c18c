"""Issue 19, failures 1-14: hostile worlds, URDFs, weights, datasets and options.

Each test is named after the failure it pins (test_fNN_...). The contract for bad
input: exit 2, exactly one line on stderr naming the file and key or option, no
traceback, nothing written. Where PyBullet's build banner could add a line, the
test runs the real console script in a fresh process (in-process, pybullet is
already imported and prints nothing).
"""
import math
import os
import resource
import subprocess
import zipfile
from pathlib import Path

import numpy as np
import pytest
from reliability_helpers import BULLETNAV, POINT_TEACHER, WORLD, cli, one_error_line

from bulletnav.core.robot.urdf_check import check_urdf, urdf_problems
from bulletnav.fileio import MAX_INPUT_BYTES
from bulletnav.resources import models_dir, urdf_path
from patience import HUNG

TIMEOUT = HUNG  # [s] a subprocess that takes longer than this has hung (tests/patience.py)


def bad(argv, capfd, *leftovers, mention=None) -> str:
    """`bulletnav argv` in-process: exit 2, one line (naming `mention`), nothing written."""
    code = cli(argv)
    out, err = capfd.readouterr()
    line = one_error_line(err)
    assert code == 2, (argv, code, err)
    assert "--json" not in argv or out == "", out
    if mention:
        assert mention in line, line
    for path in leftovers:
        assert not Path(path).exists(), f"{path} left behind by {argv}"
    return line


def bad_process(argv, *leftovers, mention=None, timeout=TIMEOUT) -> str:
    """The same through the console script in a fresh process (banner and all)."""
    proc = subprocess.run([BULLETNAV, *map(str, argv)], capture_output=True, text=True,
                          timeout=timeout)
    line = one_error_line(proc.stderr)
    assert proc.returncode == 2, (argv, proc.returncode, proc.stderr)
    if mention:
        assert mention in line, line
    for path in leftovers:
        assert not Path(path).exists(), f"{path} left behind by {argv}"
    return line


def world_file(tmp_path, text: str, name: str = "w.toml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


# ---- 3: files are regular files of at most 10 MB --------------------------------------

def _huge(tmp_path, name: str) -> Path:
    """A sparse file one byte over the limit (no disk space used)."""
    path = tmp_path / name
    with open(path, "wb") as f:
        f.truncate(MAX_INPUT_BYTES + 1)
    return path


def _readers(tmp_path, path) -> list[list]:
    """Every kind of input file, pointed at `path`."""
    world = world_file(tmp_path, WORLD)
    return [["world", "check", path], ["world", "show", path, "--out", tmp_path / "w.png"],
            ["run", path, *POINT_TEACHER, "--json"],
            ["robot", "straight", "--distance", "0.5", "--speed", "0.2", "--urdf", path],
            ["run", world, "--navigator", "context", "--robot", "point", "--sonar", "ideal",
             "--model", path],
            ["train", "--net", "reactive", "--algo", "rprop", "--epochs", "1", "--data", path,
             "--out", tmp_path / "n.safetensors"]]


def test_f03_dev_zero_is_refused_at_once(tmp_path, capfd):
    for argv in _readers(tmp_path, "/dev/zero"):
        line = bad(argv, capfd, tmp_path / "w.png", tmp_path / "n.safetensors")
        assert "/dev/zero" in line and "not a regular file" in line, line


def test_f03_fifo_does_not_hang(tmp_path):
    fifo = tmp_path / "pipe.toml"
    os.mkfifo(fifo)
    for argv in _readers(tmp_path, fifo):
        line = bad_process(argv, tmp_path / "w.png", tmp_path / "n.safetensors", timeout=HUNG)
        assert str(fifo) in line, line


def test_f03_file_over_10_mb_is_refused(tmp_path, capfd):
    for argv in _readers(tmp_path, _huge(tmp_path, "huge.bin")):
        line = bad(argv, capfd, tmp_path / "w.png", tmp_path / "n.safetensors")
        assert "huge.bin" in line and "10 MB" in line, line


# ---- 7, 9: weights are checked before PyBullet, and only where they apply --------------

def _garbage_model(tmp_path) -> Path:
    path = tmp_path / "random.bin"
    path.write_bytes(bytes(range(256)) * 2)
    return path


def test_f07_bad_model_is_one_line_before_the_banner(tmp_path):
    world, model = world_file(tmp_path, WORLD), _garbage_model(tmp_path)
    wrong = models_dir() / "context-36-18-12-rprop.safetensors"  # a point net for the tricycle
    cases = [["run", world, "--navigator", "context", "--robot", "point", "--model", model],
             ["run", world, "--navigator", "context", "--model", wrong, "--record", tmp_path / "x.rrd"],
             ["flow", world, "--navigator", "context", "--goal", "3.5", "1.6", "--model", model,
              "--out", tmp_path / "f.png"]]
    for argv in cases:
        bad_process(argv, tmp_path / "x.rrd", tmp_path / "f.png", mention="--model")


@pytest.mark.parametrize("navigator", ["teacher", "goal", "potential", "vfh"])
def test_f09_model_for_a_navigator_without_weights(navigator, tmp_path, capfd):
    world, model = world_file(tmp_path, WORLD), _garbage_model(tmp_path)
    results = tmp_path / "r.jsonl"
    line = bad(["run", world, "--navigator", navigator, "--robot", "point", "--model", model,
                "--json"], capfd, mention="--model")
    assert f"--navigator {navigator}" in line, line
    bad(["eval", world, "--navigator", navigator, "--robot", "point", "--model", model,
         "--results", results, "--no-progress"], capfd, results, mention="--model")
    bad(["flow", world, "--navigator", navigator, "--goal", "3.5", "1.6", "--model", model,
         "--out", tmp_path / "f.png"], capfd, tmp_path / "f.png", mention="--model")


# ---- 8: datasets are finite float arrays of the right shapes, targets in [0, 1] --------

def _dataset(tmp_path, name, inputs=None, targets=None, **extra) -> Path:
    rng = np.random.default_rng(0)
    arrays = {"inputs": rng.uniform(-1, 1, (40, 24)) if inputs is None else inputs,
              "targets": rng.uniform(0, 1, (40, 12)) if targets is None else targets, **extra}
    path = tmp_path / f"{name}.npz"
    np.savez(path, **arrays)
    return path


def _bad_datasets(tmp_path) -> dict[str, Path]:
    x, t = np.random.default_rng(1).uniform(0, 1, (40, 24)), np.random.default_rng(2).uniform(0, 1, (40, 12))
    nan_x, inf_t = x.copy(), t.copy()
    nan_x[3, 4], inf_t[0, 0] = np.nan, np.inf
    return {"nan_inputs": _dataset(tmp_path, "nan_inputs", inputs=nan_x),
            "inf_targets": _dataset(tmp_path, "inf_targets", targets=inf_t),
            "targets_1e6": _dataset(tmp_path, "targets_1e6", targets=t * 1e6),
            "negative_targets": _dataset(tmp_path, "negative_targets", targets=t - 0.5),
            "datetime": _dataset(tmp_path, "datetime", inputs=np.zeros((40, 24), "datetime64[s]")),
            "complex": _dataset(tmp_path, "complex", inputs=x + 1j),
            "string_targets": _dataset(tmp_path, "string_targets", targets=t.astype(str)),
            "float_trajectory": _dataset(tmp_path, "float_trajectory", trajectory=np.zeros(40)),
            "wrong_shape": _dataset(tmp_path, "wrong_shape", inputs=x[:, :20])}


def test_f08_bad_dataset_values_write_no_weights(tmp_path, capfd):
    out = tmp_path / "net.safetensors"
    for name, data in _bad_datasets(tmp_path).items():
        line = bad(["train", "--net", "reactive", "--algo", "rprop", "--epochs", "2", "--data", data,
                    "--out", out, "--json"], capfd, out, mention=f"--data {data}")
        assert "Warning" not in line, (name, line)


def test_f08_context_dataset_with_nan_contexts(tmp_path, capfd):
    contexts = np.zeros((40, 12))
    contexts[5, 5] = np.nan
    data = _dataset(tmp_path, "ctx", targets=np.full((40, 12), 0.5), contexts=contexts)
    out = tmp_path / "net.safetensors"
    bad(["train", "--net", "context", "--algo", "rprop", "--epochs", "2", "--data", data, "--out", out],
        capfd, out, mention="--data")


def test_f08_zip_bomb_is_refused_unopened(tmp_path, capfd):
    """200 MB of zeros compress to 200 kB: refused by the declared sizes alone."""
    path = tmp_path / "bomb.npz"
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as zf, \
            zf.open("inputs.npy", "w", force_zip64=True) as member:
        for _ in range(200):
            member.write(bytes(1_000_000))
    bad(["train", "--net", "reactive", "--algo", "rprop", "--epochs", "1", "--data", path,
         "--out", tmp_path / "n.safetensors"], capfd, tmp_path / "n.safetensors", mention="unpacked")


def test_f08_a_valid_dataset_still_trains(tmp_path, capfd):
    data, out = _dataset(tmp_path, "good"), tmp_path / "net.safetensors"
    assert cli(["train", "--net", "reactive", "--algo", "rprop", "--epochs", "2", "--data", data,
                "--out", out, "--json"]) == 0 and out.is_file()


# ---- 1, 2, 4: world bounds: arena 1 m to 1 km, sizes above 1 mm, counts --------------

def _edited(tmp_path, old: str, new: str, name: str = "w.toml") -> Path:
    assert old in WORLD
    return world_file(tmp_path, WORLD.replace(old, new), name)


def test_f01_huge_arena_world_show(tmp_path, capfd):
    path = _edited(tmp_path, "arena = [4.0, 3.0]", "arena = [1e308, 1e308]")
    png = tmp_path / "w.png"
    line = bad(["world", "show", path, "--out", png], capfd, png, mention=f"{path}: arena[0]")
    assert "[1, 1000] m" in line, line


def test_f01_huge_box_run(tmp_path, capfd):
    for size in ("[1e308, 0.8, 0.6]", "[0.4, 0.8, 1e308]"):
        path = _edited(tmp_path, "size = [0.4, 0.8, 0.6]", f"size = {size}")
        bad(["run", path, *POINT_TEACHER, "--json"], capfd, mention=f"{path}: box[0].size")
    tall = _edited(tmp_path, "size = [0.4, 0.8, 0.6]", "size = [0.4, 0.8, 900.0]")
    bad(["run", tall, *POINT_TEACHER], capfd, mention="more than the arena's longer side")


def test_f01_a_1_km_arena_still_draws(tmp_path, capfd):
    path = _edited(tmp_path, "arena = [4.0, 3.0]", "arena = [1000.0, 1000.0]")
    png = tmp_path / "w.png"
    assert cli(["world", "show", path, "--out", png]) == 0
    assert 10_000 < png.stat().st_size < 2_000_000


def test_f02_tiny_arena_is_refused(tmp_path, capfd):
    path = _edited(tmp_path, "arena = [4.0, 3.0]", "arena = [1e-300, 3.0]")
    bad(["run", path, "--navigator", "teacher", "--dynamics", "kinematic", "--sonar", "ideal", "--json"],
        capfd, mention=f"{path}: arena[0]: must lie in [1, 1000] m")
    small = _edited(tmp_path, "size = [0.4, 0.8, 0.6]", "size = [0.4, 0.8, 0.0005]")
    bad(["world", "check", small], capfd, mention="box[0].size[2]: must lie in (0.001, 1000] m")


def test_f02_start_equal_to_goal(tmp_path, capfd):
    path = _edited(tmp_path, "goal = [3.5, 1.6]", "goal = [0.5, 1.5]")
    line = bad(["run", path, *POINT_TEACHER], capfd, mention=f"{path}: task[0].goal")
    assert "xinf" not in line and "at least 0.3 m" in line, line
    near = _edited(tmp_path, "goal = [3.5, 1.6]", "goal = [0.5, 1.8]")  # 0.3 m: a task still
    assert cli(["run", near, *POINT_TEACHER]) == 0
    assert "xinf" not in capfd.readouterr().out


def limit_world(arena: float, n_objects: int = 2000, n_tasks: int = 100) -> str:
    """n_objects on a grid above a free band where n_tasks cross the arena."""
    band, side = 2.0, math.ceil(math.sqrt(n_objects))
    step = (arena - band) / side
    lines = ['name = "limit"', f"arena = [{arena}, {arena}]"]
    for k in range(n_objects):
        x, y = (k % side + 0.5) * step, band + (k // side + 0.5) * step
        lines += (["[[cylinder]]", f"center = [{x:.6f}, {y:.6f}]", f"radius = {step / 4:.6f}", "height = 0.5"]
                  if k % 2 else
                  ["[[box]]", f"center = [{x:.6f}, {y:.6f}]", f"size = [{step / 2:.6f}, {step / 2:.6f}, 0.5]"])
    for t in range(n_tasks):
        lines += ["[[task]]", f"start = [0.5, {0.5 + t * 0.005:.6f}, 0.0]",
                  f"goal = [{arena - 0.5}, {0.5 + t * 0.005:.6f}]"]
    return "\n".join(lines) + "\n"


def test_f04_too_many_objects_or_tasks(tmp_path, capfd):
    many = world_file(tmp_path, limit_world(1000.0, n_objects=10_000), "many.toml")
    bad(["world", "show", many, "--out", tmp_path / "w.png"], capfd, tmp_path / "w.png",
        mention=f"{many}: box, cylinder: 5000 boxes and 5000 cylinders: a world holds at most 2000")
    tasks = world_file(tmp_path, limit_world(20.0, n_objects=10, n_tasks=101), "tasks.toml")
    bad(["run", tasks, *POINT_TEACHER], capfd, mention=f"{tasks}: task: 101 tasks")


@pytest.mark.parametrize("arena", [4.0, 18.0, 1000.0])
def test_f04_world_show_at_the_limit_is_bounded(arena, tmp_path):
    """2,000 objects and 100 tasks: the CPU time of the whole `world show` process (wall
    time would measure whatever else shares the machine)."""
    path = world_file(tmp_path, limit_world(arena))
    png = tmp_path / "w.png"
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    proc = subprocess.run([BULLETNAV, "world", "show", str(path), "--out", str(png)],
                          capture_output=True, text=True, timeout=TIMEOUT)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    assert proc.returncode == 0 and png.stat().st_size > 10_000, proc.stderr
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    assert cpu < 10.0, f"world show took {cpu:.1f} s of CPU"  # 40 s before; ~3 s unloaded, 5.2 under load


# ---- 10-13: numeric options have bounds, and the messages state them ------------------

def test_f10_dt_at_most_1_s(tmp_path, capfd):
    world = world_file(tmp_path, WORLD)
    for dt in ("1e6", "1.5", "0.001"):
        line = bad(["run", world, "--navigator", "teacher", "--dynamics", "bullet", "--dt", dt, "--json"],
                   capfd, mention="--dt")
        assert "[0.01, 1] s" in line, line
    assert cli(["run", world, "--navigator", "teacher", "--dynamics", "kinematic", "--sonar", "ideal",
                "--dt", "1.0", "--max-steps", "3"]) in (0, 1)


def test_f10_tiny_step_or_speed_cannot_overflow_the_budget(tmp_path, capfd):
    """1e-320 m steps made the budget infinite (OverflowError), 1e-200 m/s x 1e-200 s zero
    (ZeroDivisionError)."""
    world = world_file(tmp_path, WORLD)
    bad(["run", world, *POINT_TEACHER, "--step", "1e-320"], capfd, mention="--step: must lie in [0.001, 1] m")
    kinematic = ["run", world, "--navigator", "teacher", "--dynamics", "kinematic", "--sonar", "ideal"]
    bad([*kinematic, "--speed", "1e-200"], capfd, mention="--speed: must lie in [0.01, 0.6] m/s")
    bad([*kinematic, "--dt", "1e-200"], capfd, mention="--dt: must lie in [0.01, 1] s")
    bad(["run", world, *POINT_TEACHER, "--max-steps", "10000000"], capfd, mention="--max-steps")


def test_f11_epochs_at_most_1e7(tmp_path, capfd):
    out = tmp_path / "n.safetensors"
    train = ["train", "--net", "reactive", "--algo", "rprop", "--out", out]
    line = bad([*train, "--epochs", "999999999999"], capfd, out, mention="--epochs")
    assert "[0, 10000000]" in line, line
    bad([*train, "--epochs", "1", "--aggregate", "1000"], capfd, out, mention="--aggregate")
    bad([*train, "--epochs", "1", "--net", "context", "--size", "5000"], capfd, out, mention="--size 5000")
    bad(["data", "context", "--size", "5000", "--out", tmp_path / "d.npz"], capfd, tmp_path / "d.npz",
        mention="--size 5000: a context dataset takes at most 1000")


def test_f12_run_speed_within_the_robots_limit(tmp_path, capfd):
    world = world_file(tmp_path, WORLD)
    for robot in ("tricycle", "point"):
        line = bad(["run", world, "--navigator", "teacher", "--robot", robot, "--speed", "1000"],
                   capfd, mention="--speed")
        assert "[0.01, 0.6] m/s" in line, line
    bad(["robot", "circle", "--steer", "20", "--seconds", "20", "--speed", "1000"], capfd,
        mention="must be <= 0.6")
    bad(["eval", world, "--navigator", "teacher", "--speed", "0.61", "--results", tmp_path / "r.jsonl"],
        capfd, tmp_path / "r.jsonl", mention="--speed")


def test_f13_messages_state_the_real_bound(tmp_path, capfd):
    world = world_file(tmp_path, WORLD)
    for workers in ("-1", "0", "100000"):
        line = bad(["eval", world, *POINT_TEACHER, "--workers", workers], capfd, mention="--workers")
        assert "must be within [1, 256]" in line, line
    for worlds in ("-3", "0"):
        line = bad(["data", "reactive", "--worlds", worlds, "--out", tmp_path / "d.npz"], capfd,
                   mention="--worlds")
        assert "must be within [1, 1000]" in line, line
    for argv in (["paper", "--workers", "0"], ["study", "surfaces", "--workers", "-1", "--out", tmp_path / "s"],
                 ["lab", "--workers", "0", "--out", tmp_path / "lab"]):
        assert "[1, 256]" in bad(argv, capfd, mention="--workers")
    assert "must be >= 1" in bad(["world", "random", "--objects", "0", "--out", tmp_path / "w.toml"], capfd)


# ---- 14: an output file that is an existing folder -------------------------------------

def test_f14_out_is_an_existing_directory(tmp_path, capfd):
    world, folder = world_file(tmp_path, WORLD), tmp_path / "existing"
    folder.mkdir()
    cases = [(["train", "--net", "reactive", "--algo", "rprop", "--epochs", "1", "--out", folder], "--out"),
             (["world", "show", world, "--out", folder], "--out"),
             (["eval", world, *POINT_TEACHER, "--results", folder, "--no-progress"], "--results"),
             (["world", "random", "--out", folder], "--out"),
             (["data", "reactive", "--size", "2", "--out", folder], "--out"),
             (["flow", world, "--goal", "3.5", "1.6", "--out", folder], "--out"),
             (["run", world, *POINT_TEACHER, "--record", folder], "--record"),
             (["paper", "--table", "2", "--results", folder], "--results")]
    for argv, option in cases:
        line = bad(argv, capfd, mention=f"{option} {folder}: is a folder")
        assert "Traceback" not in line
    assert list(folder.iterdir()) == []


# ---- 5, 6: URDFs are checked whole (joints, meshes, physics) before PyBullet -----------

SHIPPED_URDF = urdf_path().read_text()
DECK_INERTIA = '<inertia ixx="0.20717" ixy="0" ixz="0" iyy="0.27069" iyz="0" izz="0.45146"/>'
WHEEL = ('<cylinder radius="0.06" length="0.02"/></geometry>\n    </collision>\n  </link>\n\n'
         '  <link name="rear_right_wheel">')
DECK_VISUAL = '<geometry><box size="0.53 0.46 0.12"/></geometry>\n      <material name="deck"/>'


def _urdf(tmp_path, name: str, old: str, new: str) -> Path:
    assert SHIPPED_URDF.count(old) >= 1, old
    path = tmp_path / f"{name}.urdf"
    path.write_text(SHIPPED_URDF.replace(old, new, 1))
    return path


def _straight(urdf, *extra) -> list:
    return ["robot", "straight", "--distance", "0.5", "--speed", "0.2", "--urdf", urdf, *extra]


def test_f05_missing_joint_is_one_line_without_the_banner(tmp_path):
    path = _urdf(tmp_path, "nojoint", '<joint name="sonar_joint"', '<joint name="sonar_jointx"')
    line = bad_process(_straight(path), mention=str(path))
    assert "lacks the joint(s) sonar_joint" in line, line


def test_f05_missing_mesh_keeps_stdout_clean(tmp_path):
    path = _urdf(tmp_path, "mesh", DECK_VISUAL, '<geometry><mesh filename="meshes/deck.obj"/></geometry>')
    proc = subprocess.run([BULLETNAV, *map(str, _straight(path))], capture_output=True, text=True,
                          timeout=TIMEOUT)
    assert proc.returncode == 2 and proc.stdout == "", proc.stdout
    assert "<mesh filename='meshes/deck.obj'>" in one_error_line(proc.stderr)
    (tmp_path / "meshes").mkdir()
    (tmp_path / "meshes" / "deck.obj").write_text("not a mesh\n")  # PyBullet would only warn, and drop it
    proc = subprocess.run([BULLETNAV, *map(str, _straight(path))], capture_output=True, text=True,
                          timeout=TIMEOUT)  # issue 25: refused before PyBullet starts
    assert proc.returncode == 2 and proc.stdout == "" and "b3Warning" not in proc.stderr, proc.stderr
    assert "<mesh filename='meshes/deck.obj'>: no triangles in the mesh" in one_error_line(proc.stderr)


URDF_PHYSICS = {  # name: (old, new, what the line names)
    "zero_inertia": (DECK_INERTIA, '<inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>',
                     "link 'base_link': <inertia"),
    "zero_mass": ('<mass value="11.0"/>', '<mass value="0"/>', "link 'base_link': <mass value='0'>"),
    "huge_mass": ('<mass value="11.0"/>', '<mass value="1e308"/>', "<mass value='1e308'>"),
    "zero_axis": ('<axis xyz="0 0 1"/>', '<axis xyz="0 0 0"/>', "joint 'steering_joint': <axis xyz='0 0 0'>"),
    "long_axis": ('<axis xyz="0 0 1"/>', '<axis xyz="0 0 2"/>', "<axis xyz='0 0 2'>"),
    "tiny_wheel": (WHEEL, WHEEL.replace('radius="0.06"', 'radius="1e-9"'),
                   "link 'rear_left_wheel' (the wheel of joint 'rear_left_wheel_joint'): <cylinder radius='1e-9'>"),
    "huge_wheel": (WHEEL, WHEEL.replace('radius="0.06"', 'radius="5"'), "<cylinder radius='5'>"),
    "not_a_body": (DECK_INERTIA, '<inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.5"/>',
                   "triangle inequality"),
    "not_definite": (DECK_INERTIA, '<inertia ixx="0.2" ixy="0.3" ixz="0" iyy="0.2" iyz="0" izz="0.3"/>',
                     "not positive definite"),
    "infinite_effort": ('<limit effort="3.0" velocity="20"/>', '<limit effort="inf" velocity="20"/>',
                        "joint 'rear_left_wheel_joint': <limit effort='inf'>"),
    "negative_velocity": ('<limit effort="3.0" velocity="20"/>', '<limit effort="3.0" velocity="-1"/>',
                          "<limit velocity='-1'>"),
}


@pytest.mark.parametrize("kind", sorted(URDF_PHYSICS))
def test_f06_physically_meaningless_urdf(kind, tmp_path, capfd):
    old, new, names = URDF_PHYSICS[kind]
    path = _urdf(tmp_path, kind, old, new)
    line = bad(_straight(path, "--json"), capfd, mention=f"{path}: ")
    assert names in line, line


def test_f06_unit_axes_within_tolerance_pass(tmp_path, capfd):
    path = _urdf(tmp_path, "tilted", '<axis xyz="0 0 1"/>', '<axis xyz="0 0.7071068 0.7071068"/>')
    assert check_urdf(path) == path
    assert urdf_problems(SHIPPED_URDF) == []


def test_f10_sonar_study_steps_cannot_hang(tmp_path, capfd):
    """A sweep or gap step of 1e-9 asked for 1e10 pings or 1.5e9 gaps."""
    out = tmp_path / "s"
    bad(["sonar", "study", "--sweep-step", "1e-9", "--out", out], capfd, out, mention="at least 0.1 deg")
    bad(["sonar", "study", "--gap-step", "1e-9", "--out", out], capfd, out, mention="[0.001, 1.5] m")
    bad(["sonar", "study", "--trials", "5000", "--out", out], capfd, out, mention="[1, 1000]")
