"""Issue 25 ("Hostile round two"): inputs that crashed or were silently wrong.

One section per class of the issue; each test pins the class, not just its
example. The contract for bad input: exit 2, exactly one line on stderr naming
the file and key or option, no traceback, nothing written; the Gym API raises
a ValueError that names the argument.
"""
import csv
import io
import struct
import subprocess
import zipfile
from pathlib import Path

import numpy as np
import pytest
from reliability_helpers import BULLETNAV, cli, one_error_line

from bulletnav.core.robot.urdf_check import check_urdf
from bulletnav.core.world.suite_csv import MAX_FIELD, read_suite
from bulletnav.errors import UserError, one_line, printable
from bulletnav.resources import worlds_dir

TIMEOUT = 60  # [s] a subprocess that takes longer has hung


def bad(argv, capfd, mention=None) -> str:
    """`bulletnav argv` in-process: exit 2, one line naming `mention`."""
    code = cli(argv)
    _, err = capfd.readouterr()
    line = one_error_line(err)
    assert code == 2, (argv, code, err)
    assert mention is None or mention in line, line
    return line


def bad_process(argv, mention=None) -> str:
    """The same in a fresh process: PyBullet's banner would be a second line."""
    proc = subprocess.run([BULLETNAV, *map(str, argv)], capture_output=True, text=True, timeout=TIMEOUT)
    line = one_error_line(proc.stderr)
    assert proc.returncode == 2, (argv, proc.returncode, proc.stderr)
    assert mention is None or mention in line, line
    return line


# ---- suite.csv: every column checked up front -------------------------------------------

SUITE = worlds_dir() / "suite"


def _suite(tmp_path, column: str, value: str) -> Path:
    """The shipped suite's folder with `column` of its first row set to `value`."""
    rows = list(csv.DictReader(io.StringIO((SUITE / "suite.csv").read_text())))
    rows[0][column] = value
    out = io.StringIO()
    writer = csv.DictWriter(out, fieldnames=list(rows[0]), lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    (tmp_path / "suite.csv").write_text(out.getvalue())
    return tmp_path


@pytest.mark.parametrize(("column", "value"), [
    ("shortest_path_m", "0"), ("shortest_path_m", "-3"), ("difficulty", "5.0"), ("difficulty", "1e300"),
    ("difficulty", "nan"), ("tier", "7"), ("tier", "0"), ("tier", "1.5"), ("family", "hexagons"),
    ("task", "-1"), ("task", "x"), ("tortuosity", "0.5"), ("dispersion", "17"), ("closest", "-1"),
    ("file", "../../etc/passwd.toml"), ("file", "/abs/w.toml"), ("file", "w.txt"), ("world", " "),
    ("world", "w" * (MAX_FIELD + 1)),
])
def test_every_suite_csv_column_is_bounded(tmp_path, column, value):
    with pytest.raises(UserError) as err:
        read_suite(_suite(tmp_path, column, value))
    message = str(err.value)
    assert message.startswith(f"{tmp_path / 'suite.csv'}: line 2") and "\n" not in message, message
    assert f"column {column}" in message or "not CSV" in message, message


def test_a_field_over_the_csv_limit_is_one_line_naming_the_line(tmp_path, capfd):
    folder = _suite(tmp_path, "world", "w" * (128 * 1024 + 1))
    line = bad(["eval", "--suite", folder, "--navigator", "teacher", "--robot", "point", "--sonar",
                "ideal", "--no-progress"], capfd, mention="suite.csv: line 2")
    assert f"at most {MAX_FIELD} characters" in line, line


def test_a_suite_task_listed_twice_is_refused(tmp_path):
    rows = (SUITE / "suite.csv").read_text().splitlines()
    (tmp_path / "suite.csv").write_text("\n".join([*rows[:2], rows[1]]) + "\n")
    with pytest.raises(UserError, match="line 3: world 'suite-scattered-t1-0' task 0 is listed twice"):
        read_suite(tmp_path)


def test_a_short_suite_row_is_refused(tmp_path):
    rows = (SUITE / "suite.csv").read_text().splitlines()
    (tmp_path / "suite.csv").write_text("\n".join([rows[0], rows[1].rsplit(",", 1)[0]]) + "\n")
    with pytest.raises(UserError, match="line 2: expected 12 fields"):
        read_suite(tmp_path)


def test_the_shipped_suite_reads_whole():
    assert len(read_suite(SUITE)) == len((SUITE / "suite.csv").read_text().splitlines()) - 1


# ---- the Gym API: clear ValueErrors naming the argument ---------------------------------

def _env(**kwargs):
    from bulletnav.runner.gym_env import SonarNavEnv

    return SonarNavEnv(**{"robot": "point", "world": "sim-1-scatter", **kwargs})


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"robot": "tricycle", "dt": 0}, "SonarNavEnv: dt: must be a number > 0 s, got 0"),
    ({"dt": float("nan")}, "SonarNavEnv: dt: must be a number > 0 s, got nan"),
    ({"dt": 5.0}, "SonarNavEnv: dt: must lie in [0.01, 1] s, got 5"),
    ({"speed": "fast"}, "SonarNavEnv: speed: must be a number > 0 m/s, got 'fast'"),
    ({"step": True}, "SonarNavEnv: step: must be a number > 0 m, got True"),
    ({"max_steps": 2.5}, "SonarNavEnv: max_steps: must be an int in [0, "),
    ({"task": 99}, "SonarNavEnv: task: must be an int in [0, "),
    ({"task": "2"}, "SonarNavEnv: task: must be an int in [0, "),
    ({"context": "yes"}, "SonarNavEnv: context: must be True or False, got 'yes'"),
    ({"robot": "tank"}, "SonarNavEnv: robot: must be one of"),
])
def test_make_refuses_bad_keywords_naming_them(kwargs, message):
    with pytest.raises(ValueError) as err:
        _env(**kwargs)
    assert str(err.value).startswith(message), str(err.value)


@pytest.mark.parametrize("task", [99, 1000, -1, "2", 2.9, True, [1]])
def test_reset_refuses_a_task_that_is_no_index_of_the_world(task):
    env = _env()
    n = len(env.world.tasks)
    with pytest.raises(ValueError, match=rf"^reset: options\['task'\]: must be an int in \[0, {n}\), got "):
        env.reset(seed=0, options={"task": task})


def test_reset_runs_the_task_it_reports():
    env = _env()
    _, info = env.reset(seed=0, options={"task": np.int64(1)})
    assert info["task"] == env.current_task == 1


@pytest.mark.parametrize(("options", "message"), [
    ({"tsk": 1}, "reset: options: unknown key 'tsk'"), ([("task", 1)], "reset: options: must be a dict"),
    ({"world_seed": -5}, "reset: options['world_seed']: must be an int in [0, "),
    ({"world_seed": "7"}, "reset: options['world_seed']: must be an int in [0, "),
])
def test_reset_refuses_bad_options(options, message):
    with pytest.raises(ValueError) as err:
        _env(world=None).reset(seed=0, options=options)
    assert str(err.value).startswith(message), str(err.value)


@pytest.mark.parametrize("action", [3.7, 0.5, -1, 12, "2", True, np.float64(1.0), np.array([1, 2])])
def test_the_vector_env_refuses_each_action_as_the_single_env_does(action):
    from bulletnav.runner.gym_vector import SonarNavVectorEnv

    single, vector = _env(), SonarNavVectorEnv(2, robot="point", world="sim-1-scatter")
    single.reset(seed=0)
    vector.reset(seed=0)
    with pytest.raises(ValueError) as one:
        single.step(action)
    with pytest.raises(ValueError) as many:
        vector.step(np.array([action, 1], dtype=object) if np.ndim(action) == 0 else [action, action])
    assert str(one.value).startswith("step: action") and str(many.value).startswith("step: action")
    if np.ndim(action) == 0:
        assert str(many.value) == str(one.value)


def test_the_vector_env_refuses_float_actions_it_used_to_truncate():
    from bulletnav.runner.gym_vector import SonarNavVectorEnv

    vector = SonarNavVectorEnv(4, robot="point", world="sim-1-scatter")
    vector.reset(seed=0)
    with pytest.raises(ValueError, match=r"^step: action: must be an int in \[0, 12\), got 3.7$"):
        vector.step([3.7, 0.5, -0.5, 11.9])
    assert vector.step(np.array([3, 0, 1, 11]))[0].shape[0] == 4


# ---- train --data: npz members checked without unpickling -------------------------------

def _npz(tmp_path, members: dict[str, bytes]) -> Path:
    path = tmp_path / "raw.npz"
    with zipfile.ZipFile(path, "w") as zf:
        for name, data in members.items():
            zf.writestr(name, data)
    return path


def _npy(array) -> bytes:
    buf = io.BytesIO()
    np.lib.format.write_array(buf, np.asanyarray(array), allow_pickle=True)
    return buf.getvalue()


def _claiming(shape) -> bytes:
    """An .npy header claiming `shape` float64, with 8 bytes of data."""
    buf = io.BytesIO()
    np.lib.format.write_array_header_1_0(buf, {"descr": "<f8", "fortran_order": False, "shape": shape})
    return buf.getvalue() + b"\0" * 8


@pytest.mark.parametrize(("members", "says"), [
    ({"inputs.npy": b"not an array", "targets.npy": b"x"}, "member 'inputs.npy' is not an .npy array"),
    ({"inputs.txt": b"x"}, "member 'inputs.txt' is not an array"),
    ({"../inputs.npy": b"x"}, "member '../inputs.npy' is not an array"),
    ({"inputs.npy": _npy(np.array([{"a": 1}], dtype=object))}, "has dtype object"),
    ({"inputs.npy": _npy(np.zeros(3, "V8"))}, "has dtype |V8"),
    ({"inputs.npy": _npy(np.zeros((1, 1, 1, 1)))}, "has 4 dimensions"),
    ({"inputs.npy": _claiming((10**9, 24))}, "more than its"),
])
def test_npz_members_are_checked_before_they_are_read(tmp_path, capfd, members, says):
    data = _npz(tmp_path, members)
    line = bad(["train", "--net", "reactive", "--algo", "rprop", "--epochs", "1", "--data", data,
                "--out", tmp_path / "n.safetensors"], capfd, mention=f"--data {data}")
    assert says in line and not (tmp_path / "n.safetensors").exists(), line


# ---- user text on the terminal: control characters escaped ------------------------------

ESC = "\x1b[2J\x1b[31m\x07\u202e\x9b"  # clear screen, red, bell, bidi override, CSI


def test_one_line_escapes_every_control_character_and_keeps_text():
    assert one_line(f"a\n b\t{ESC}é 東") == "a b \\x1b[2J\\x1b[31m\\x07\\u202e\\x9bé 東"
    assert printable("plain text: ok") == "plain text: ok"


@pytest.mark.parametrize("argv", [
    ["world", "check", f"/nonexistent/{ESC}.toml"],
    ["run", f"/nonexistent/{ESC}.toml", "--navigator", "teacher", "--robot", "point"],
    ["robot", "straight", "--distance", "0.5", "--speed", "0.2", "--urdf", f"/nonexistent/{ESC}.urdf"],
    ["run", "sim-1-scatter", "--navigator", f"nav{ESC}"],
])
def test_user_text_reaches_the_terminal_escaped(argv, capfd):
    cli(argv)
    _, err = capfd.readouterr()
    line = one_error_line(err)
    assert line.isprintable() and "\\x1b[2J" in line, line


def test_a_suite_field_with_escapes_is_quoted_escaped(tmp_path, capfd):
    folder = _suite(tmp_path, "family", f"fam{ESC}")
    line = bad(["eval", "--suite", folder, "--navigator", "teacher", "--robot", "point", "--no-progress"],
               capfd, mention="column family")
    assert line.isprintable() and "fam\\x1b[2J" in line, line


# ---- URDF meshes: read with trimesh before PyBullet sees them ---------------------------

SHIPPED_URDF = Path(__file__).resolve().parents[2] / "urdf" / "tricycle.urdf"
FORK_BOX = '<geometry><box size="0.05 0.07 0.01"/></geometry>'


def _urdf_with_mesh(tmp_path, filename: str, data: bytes | None = None, name: str = "fork.stl") -> Path:
    """The shipped tricycle with its steering fork's collision box a <mesh filename>."""
    if data is not None:
        (tmp_path / name).write_bytes(data)
    text = SHIPPED_URDF.read_text()
    collision = text.index("<collision>", text.index('<link name="steering_fork">'))
    at = text.index(FORK_BOX, collision)
    text = text[:at] + f'<geometry><mesh filename="{filename}"/></geometry>' + text[at + len(FORK_BOX):]
    path = tmp_path / "robot.urdf"
    path.write_text(text)
    return path


def _binary_stl(triangles: np.ndarray, count: int | None = None) -> bytes:
    """A binary STL of (n, 3, 3) corners; `count` overrides the header's triangle count."""
    body = b"".join(struct.pack("<12fH", 0, 0, 0, *tri.ravel(), 0) for tri in triangles)
    return b"\0" * 80 + struct.pack("<I", len(triangles) if count is None else count) + body


TETRA = np.array([[[0, 0, 0], [0.05, 0, 0], [0, 0.05, 0]], [[0, 0, 0], [0, 0.05, 0], [0, 0, 0.05]],
                  [[0, 0, 0], [0, 0, 0.05], [0.05, 0, 0]], [[0.05, 0, 0], [0, 0, 0.05], [0, 0.05, 0]]])


@pytest.mark.parametrize(("data", "says"), [
    (b"\0" * 80 + struct.pack("<I", 85_899_346) + b"\0" * 4, "claims 85,899,346 triangles"),
    (_binary_stl(TETRA, count=5), "claims 5 triangles"),
    (_binary_stl(TETRA)[:-1], "claims 4 triangles"),
    (b"\0" * 40, "84-byte header"),
    (b"solid x\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\nendloop\nendfacet\nendsolid\n", "binary STL"),
    (_binary_stl(np.zeros((3, 3, 3))), "degenerate mesh"),
    (_binary_stl(np.full((2, 3, 3), np.nan)), "finite"),
])
def test_a_urdf_stl_that_would_crash_or_vanish_in_pybullet_is_one_line(tmp_path, capfd, data, says):
    urdf = _urdf_with_mesh(tmp_path, "fork.stl", data)
    line = bad(["robot", "straight", "--distance", "0.5", "--speed", "0.2", "--urdf", urdf], capfd,
               mention=f"{urdf}: <mesh filename='fork.stl'>")
    assert says in line, line
    results = tmp_path / "r.jsonl"  # eval: refused up front, not 'worker process died' rows
    assert bad(["eval", "sim-1-scatter", "--urdf", urdf, "--workers", "1", "--no-progress", "--results",
                results], capfd) == line and not results.exists()


@pytest.mark.parametrize(("name", "data", "says"), [
    ("fork.obj", b"hello world\n", "no triangles"), ("fork.ply", b"ply\n", "unknown mesh format '.ply'"),
    ("fork.dae", b"<not collada", "cannot read the mesh"), ("fork", b"x", "unknown mesh format ''"),
])
def test_a_urdf_mesh_pybullet_would_drop_is_refused(tmp_path, capfd, name, data, says):
    urdf = _urdf_with_mesh(tmp_path, name, data, name)
    line = bad(["run", "sim-1-scatter", "--urdf", urdf, "--json"], capfd, mention=f"<mesh filename={name!r}>")
    assert says in line, line


def test_a_urdf_naming_etc_passwd_is_one_line_before_the_banner(tmp_path):
    urdf = _urdf_with_mesh(tmp_path, "/etc/passwd")
    for argv in (["robot", "straight", "--distance", "0.5", "--speed", "0.2", "--urdf", urdf],
                 ["run", "sim-1-scatter", "--urdf", urdf]):
        line = bad_process(argv, mention=f"{urdf}: <mesh filename='/etc/passwd'>: unknown mesh format")
        assert "bulletnav-urdf-" not in line, line


def test_a_sound_urdf_mesh_loads_in_pybullet(tmp_path, capfd):
    urdf = _urdf_with_mesh(tmp_path, "fork.stl", _binary_stl(TETRA))
    assert cli(["robot", "straight", "--distance", "0.3", "--speed", "0.2", "--urdf", urdf]) == 0
    err = capfd.readouterr().err
    assert "Warning" not in err and "error" not in err, err  # PyBullet loaded the mesh without a word


def test_a_bad_mesh_scale_is_refused(tmp_path):
    urdf = _urdf_with_mesh(tmp_path, "fork.stl", _binary_stl(TETRA))
    urdf.write_text(urdf.read_text().replace('filename="fork.stl"', 'filename="fork.stl" scale="1 0 nan"'))
    with pytest.raises(UserError, match="<mesh scale='1 0 nan'>: expected 3 finite number"):
        check_urdf(urdf)


# ---- world meshes: one line, and the real reason ----------------------------------------

MESH_WORLD = """name = "w"
arena = [4.0, 3.0]

[[mesh]]
file = "{file}"
center = [2.0, 1.5]

[[task]]
start = [0.5, 0.5, 0]
goal = [3.5, 2.5]
"""


def _box_obj(size, z0=0.0) -> str:
    """A closed box of `size` (x, y, z) [m] from z0 up, as OBJ text (outward winding)."""
    sx, sy, sz = size
    v = [(x * sx - sx / 2, y * sy - sy / 2, z0 + z * sz) for x in (0, 1) for y in (0, 1) for z in (0, 1)]
    f = [(1, 2, 4), (1, 4, 3), (5, 7, 8), (5, 8, 6), (1, 5, 6), (1, 6, 2), (3, 4, 8), (3, 8, 7),
         (1, 3, 7), (1, 7, 5), (2, 6, 8), (2, 8, 4)]
    return "".join(f"v {a} {b} {c}\n" for a, b, c in v) + "".join(f"f {a} {b} {c}\n" for a, b, c in f)


def _mesh_world(tmp_path, name: str, text: str) -> Path:
    (tmp_path / name).write_text(text)
    path = tmp_path / "w.toml"
    path.write_text(MESH_WORLD.format(file=name))
    return path


FLAT_TETRA = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0.3 0.3 0\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n"


@pytest.mark.parametrize("text", [FLAT_TETRA, _box_obj((0.5, 0.5, 0.0)), _box_obj((0.0, 0.0, 0.6))])
def test_a_zero_volume_world_mesh_is_one_line_without_warnings(tmp_path, text):
    world = _mesh_world(tmp_path, "flat.obj", text)
    line = bad_process(["world", "check", world], mention="mesh[0].file")
    assert "Warning" not in line, line


@pytest.mark.parametrize("size", [(1e-6, 0.5, 0.6), (0.5, 0.001, 0.6)])
def test_a_too_thin_world_mesh_says_so_with_its_size(tmp_path, capfd, size):
    world = _mesh_world(tmp_path, "thin.obj", _box_obj(size))
    line = bad(["world", "check", world], capfd, mention="too thin")
    assert "at least 0.005 m" in line and "does not reach" not in line, line


# ---- a task's start: the tricycle's whole footprint clear ---------------------------------

def _start_world(tmp_path, obstacle: str, start: str, walls: bool = False) -> Path:
    path = tmp_path / "start.toml"
    path.write_text(f'name = "start"\narena = [4.0, 3.0]\nwalls = {str(walls).lower()}\n\n{obstacle}\n\n'
                    f"[[task]]\nstart = {start}\ngoal = [3.5, 2.5]\n")
    return path


BOX_AHEAD = "[[box]]\ncenter = [1.57, 1.5]\nsize = [0.4, 0.4, 0.8]"  # its edge 0.37 m east of x = 1


@pytest.mark.parametrize(("obstacle", "start", "names"), [
    (BOX_AHEAD, "[1.0, 1.5, 0]", "box[0]"),
    ("[[cylinder]]\ncenter = [1.57, 1.5]\nradius = 0.2\nheight = 0.8", "[1.0, 1.5, 0]", "cylinder[0]"),
    (BOX_AHEAD, "[2.14, 1.5, 180]", "box[0]"),
    (BOX_AHEAD, "[1.57, 0.93, 90]", "box[0]"),
])
def test_a_start_whose_footprint_meets_an_object_is_refused_naming_it(tmp_path, capfd, obstacle, start, names):
    world = _start_world(tmp_path, obstacle, start)
    line = bad(["world", "check", world], capfd, mention="task[0].start: the tricycle's footprint")
    assert line.endswith(f"meets {names}") and "0.53 m x 0.46 m" in line, line
    bad(["run", world, "--json"], capfd, mention="task[0].start")


def test_a_start_facing_a_wall_is_refused_naming_the_wall(tmp_path, capfd):
    world = _start_world(tmp_path, BOX_AHEAD, "[0.37, 0.5, 180]", walls=True)
    bad(["world", "check", world], capfd, mention="meets the wall at x = 0")


def test_a_start_with_the_box_behind_it_is_accepted(tmp_path, capfd):
    world = _start_world(tmp_path, BOX_AHEAD, "[1.0, 1.5, 180]")
    assert cli(["world", "check", world]) == 0, capfd.readouterr().err


def test_a_mesh_pybullet_drops_anyway_is_an_error_not_a_warning(tmp_path):
    """The backstop behind urdf_meshes.py: PyBullet's 'cannot extract mesh' warning is an error
    (an ASCII STL, which the check refuses, loaded here without the check)."""
    from bulletnav.sim.client import connect
    from bulletnav.sim.robot_parts import _load_urdf

    urdf = _urdf_with_mesh(tmp_path, "fork.stl", b"solid x\nendsolid x\n")
    client = connect()
    try:
        with pytest.raises(UserError, match=r"robot.urdf: PyBullet dropped a mesh: .*cannot extract mesh"):
            _load_urdf(client, urdf, urdf, (0, 0, 0), (0, 0, 0, 1), 0)
        assert client.getNumBodies() == 0
    finally:
        client.disconnect()
