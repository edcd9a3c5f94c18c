"""render_mode="rgb_array": a top-down frame of the robot, its sonar arcs and its path,
fast enough to watch; and `import bulletnav` registering the env without importing gymnasium."""
from __future__ import annotations

import subprocess
import sys
import time
import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from bulletnav.core.world.model import Box, Task, World
from bulletnav.runner import gym_render
from bulletnav.runner.gym_env import ENV_ID, SonarNavEnv
from bulletnav.runner.gym_render import FrameGeometry, sector_arcs
from patience import HUNG

CORRIDOR = World("gym-box", (5.0, 4.0), boxes=(Box((2.5, 2.0), (0.6, 1.6, 0.6)),),
                 tasks=(Task((0.7, 2.0, 0.0), (4.3, 2.0)),))


def colour_at(frame, geom, xy):
    row, col = geom.pixels(np.array([xy], float))
    return tuple(int(v) for v in frame[row[0], col[0]])


def near(frame, geom, xy, colour, px=2) -> bool:
    """Some pixel within px of the world point xy has `colour`."""
    row, col = geom.pixels(np.array([xy], float))
    patch = frame[max(0, row[0] - px):row[0] + px + 1, max(0, col[0] - px):col[0] + px + 1]
    return bool((patch == np.array(colour, np.uint8)).all(axis=-1).any())


def test_metadata_lists_the_mode_and_a_rate():
    assert SonarNavEnv.metadata["render_modes"] == ["rgb_array"]
    assert SonarNavEnv.metadata["render_fps"] == 5  # one frame per 0.2 s control step
    assert SonarNavEnv(robot="tricycle", dt=0.1).metadata["render_fps"] == 10
    with pytest.raises(ValueError, match="render_mode"):
        SonarNavEnv(render_mode="human")


@pytest.mark.parametrize("robot", ["point", "tricycle"])
def test_render_returns_an_rgb_frame_showing_robot_arcs_and_path(robot):
    env = gymnasium.make(ENV_ID, robot=robot, world=CORRIDOR, task=0, render_mode="rgb_array")
    env.reset(seed=0)
    first = env.render()
    for _ in range(4):
        env.step(0 if robot == "point" else 3)
    frame = env.render()
    assert frame.dtype == np.uint8 and frame.ndim == 3 and frame.shape[2] == 3
    assert frame.shape == first.shape and not np.array_equal(frame, first)
    inner = env.unwrapped
    geom = inner._canvas.geom
    pose = inner.true_pose()
    assert near(frame, geom, (pose.x, pose.y), gym_render.ROBOT)
    assert near(frame, geom, (0.7, 2.0), gym_render.START)  # where the path began
    mid = np.mean(inner._path[1:3], axis=0)
    assert near(frame, geom, tuple(mid), gym_render.PATH)
    assert colour_at(frame, geom, (2.5, 2.0)) == gym_render.OBJECT  # the box's centre
    view = inner._view()
    arcs = sector_arcs(view.sonar_xy, view.reference, view.ranges)
    assert arcs and all(near(frame, geom, tuple(a[len(a) // 2]), gym_render.ARC) for a in arcs)
    env.close()


def test_render_without_a_mode_warns_and_before_reset_raises():
    env = SonarNavEnv(world=CORRIDOR)
    env.reset(seed=0)
    with pytest.warns(UserWarning, match="render_mode"):
        assert env.render() is None
    with pytest.raises(RuntimeError, match="reset"):
        SonarNavEnv(render_mode="rgb_array").render()


def test_env_checker_render_check_passes():
    env = gymnasium.make(ENV_ID, robot="point", world=CORRIDOR, render_mode="rgb_array")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env.unwrapped)
    env.close()


@pytest.mark.timing
def test_point_robot_renders_at_least_30_frames_per_second():
    """Step and render together, best of three rounds of 30 frames, by this process's CPU
    time (PyBullet DIRECT runs in it): the cost of a frame, not how busy the machine is. At
    load average 12 on 2 cores with 2 spinners: 190-550 frames per CPU second, but 16-44
    per wall-clock second, which made a wall-clock bound of 30 flake."""
    env = SonarNavEnv(robot="point", render_mode="rgb_array")
    env.reset(seed=2)
    rates = []
    for _ in range(3):
        start = time.process_time()
        for _ in range(30):
            _, _, term, trunc, _ = env.step(env.action_space.sample())
            env.render()
            if term or trunc:
                env.reset()
        rates.append(30 / (time.process_time() - start))
    assert max(rates) >= 30, rates
    env.close()


def test_frame_geometry_maps_corners():
    g = FrameGeometry((0.0, 0.0), 10.0, (40, 50))
    rows, cols = g.pixels(np.array([(0.05, 0.05), (4.95, 3.95)]))
    assert rows.tolist() == [39, 0] and cols.tolist() == [0, 49]
    with pytest.raises(ValueError):
        FrameGeometry((0.0, 0.0), 0.0, (40, 50))


def test_record_video_writes_a_file(tmp_path):
    pytest.importorskip("moviepy")
    from gymnasium.wrappers import RecordVideo
    env = RecordVideo(gymnasium.make(ENV_ID, world=CORRIDOR, render_mode="rgb_array"), str(tmp_path / "videos"),
                      episode_trigger=lambda i: True, disable_logger=True)
    env.reset(seed=0)
    for _ in range(10):
        _, _, term, trunc, _ = env.step(0)
        if term or trunc:
            break
    env.close()
    videos = list((tmp_path / "videos").glob("*.mp4"))
    assert videos and videos[0].stat().st_size > 1000


def _python(code: str) -> str:
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=HUNG, check=True)
    return done.stdout.strip()


def test_import_bulletnav_registers_without_importing_gymnasium():
    out = _python("import sys, bulletnav; light = 'gymnasium' not in sys.modules and 'numpy' not in sys.modules; "
                  "import gymnasium; print(light, 'bulletnav/SonarNav-v0' in gymnasium.registry, "
                  "'bulletnav.runner.gym_env' in sys.modules)")
    assert out == "True True False"  # light, registered, env module not loaded until make()
    assert _python("import gymnasium, bulletnav; print('bulletnav/SonarNav-v0' in gymnasium.registry)") == "True"
    assert _python("import gymnasium, bulletnav.gym_env as g; print(g.ENV_ID in gymnasium.registry)") == "True"
