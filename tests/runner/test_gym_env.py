"""The Gymnasium environment: check_env clean, deterministic resets, rewards that mean it."""
import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from bulletnav.core.world.model import Box, Task, World
from bulletnav.runner.gym_env import ENV_ID, PROGRESS_REWARD, SonarNavEnv

CORRIDOR = World("gym-box", (5.0, 4.0), boxes=(Box((2.5, 2.0), (0.6, 1.6, 0.6)),),
                 tasks=(Task((0.7, 2.0, 0.0), (4.3, 2.0)), Task((0.7, 0.5, 0.0), (1.3, 0.5))))


@pytest.mark.parametrize("kwargs", [{"robot": "point"}, {"robot": "tricycle"},
                                    {"robot": "point", "context": False, "world": CORRIDOR},
                                    {"robot": "tricycle", "dynamics": "bullet", "sonar": "realistic",
                                     "world": CORRIDOR, "max_steps": 20, "pose": "odometry"}])
def test_check_env_passes_without_warnings(kwargs):
    env = gymnasium.make(ENV_ID, **kwargs)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env.unwrapped, skip_render_check=True)
    env.close()


def test_spaces_follow_the_paper():
    point, tri = SonarNavEnv(robot="point"), SonarNavEnv(robot="tricycle")
    assert point.action_space.n == 12 and tri.action_space.n == 7
    assert point.observation_space.shape == (36,) and SonarNavEnv(context=False).observation_space.shape == (24,)
    assert point.observation_space.high[0] == pytest.approx(1.0) and tri.observation_space.high[0] == pytest.approx(1.5)


def rollout(env, seed, actions):
    obs, info = env.reset(seed=seed)
    out = [obs]
    for a in actions:
        obs, reward, term, trunc, info = env.step(a)
        out.append(np.append(obs, reward))
        if term or trunc:
            break
    return np.concatenate(out), info


def test_same_seed_same_episode_other_seed_other_world():
    env = SonarNavEnv(robot="point")
    actions = [0, 1, 11, 0, 2, 0, 0, 10] * 3
    a, info_a = rollout(env, 7, actions)
    b, info_b = rollout(env, 7, actions)
    c, info_c = rollout(env, 8, actions)
    assert np.array_equal(a, b) and info_a == info_b
    assert info_c["world"] != info_a["world"]
    env.close()


@pytest.mark.parametrize("gamma", [1.0, 0.9])
def test_reaching_the_goal_pays_one_plus_the_start_potential(gamma):
    env = SonarNavEnv(robot="point", world=CORRIDOR, task=1, gamma=gamma)
    env.reset(seed=0)
    discounted, term = 0.0, False
    for t in range(10):
        _, reward, term, trunc, info = env.step(0)  # straight at the goal, 0.6 m away
        discounted += gamma**t * reward
        if term:
            break
    assert term and info["outcome"] == "success" and info["is_success"] is True
    # F = gamma Phi(s') - Phi(s), Phi = 0 at the end: the discounted shaping sums to -Phi(s0)
    assert discounted == pytest.approx(gamma**t + PROGRESS_REWARD * 0.6, abs=1e-9)


def test_contact_terminates_with_minus_one_and_the_last_potential():
    env = SonarNavEnv(robot="point", world=CORRIDOR, task=0)
    obs, info = env.reset(seed=0)
    for _ in range(40):
        before = info["goal_distance"]
        _, reward, term, trunc, info = env.step(0)
        if term:
            break
    assert info["outcome"] == "collision" and info["is_success"] is False
    assert reward == pytest.approx(-1.0 + PROGRESS_REWARD * before, abs=1e-12)  # Phi = 0 at the end
    assert info["hit"] == "box[0]"


def test_context_units_follow_the_chosen_direction():
    env = SonarNavEnv(robot="point", world=CORRIDOR, task=0)
    obs, _ = env.reset(seed=0)
    assert np.all(obs[24:] == 0)  # no context at the start of a trajectory
    obs, *_ = env.step(3)  # 90 deg left of the goal
    assert int(np.argmax(obs[24:])) == 3


def test_bad_action_and_step_before_reset():
    env = SonarNavEnv(robot="tricycle")
    with pytest.raises(RuntimeError):
        env.step(0)
    env.reset(seed=1)
    with pytest.raises(ValueError):
        env.step(7)
    with pytest.raises(ValueError):
        SonarNavEnv(robot="hovercraft")


def test_make_by_module_path_without_importing_first():
    env = gymnasium.make("bulletnav.runner.gym_env:bulletnav/SonarNav-v0", robot="tricycle")
    assert env.action_space.n == 7
    env.close()
