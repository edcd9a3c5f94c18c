"""The Gym env with its default options (random worlds, autoreset): native vector env vs SyncVectorEnv.

    make_vec("bulletnav/SonarNav-v0", num_envs=64, vectorization_mode="vector_entry_point", robot="point")
    make_vec(..., num_envs=8, vectorization_mode="sync", robot="point")

Random actions; env-steps per CPU second of this process (one core; other jobs on
the machine do not inflate it), both in the same run, each after its first reset.
The world pool (runner/gym_pool.py, 64 worlds by default) is built first, once,
and its time printed apart: an RL run builds it once and then resets for hours.
`--pool 0` measures the old fresh world per reset.
Target (issue 28): >= 20x.

    .venv/bin/python bench/bench_gym_resets.py            # 64 x 200 native, 8 x 100 sync steps
    .venv/bin/python bench/bench_gym_resets.py --quick    # 64 x 50, 8 x 30
"""
from __future__ import annotations

import argparse
import os
import time

import gymnasium as gym
import numpy as np

import bulletnav.runner.gym_env  # noqa: F401  (registers the id)
from bulletnav.runner.gym_env import ENV_ID
from bulletnav.runner.gym_pool import POOL_SEED, pooled


def cpu(fn):
    t0 = time.process_time()
    out = fn()
    return out, time.process_time() - t0


def measure(mode: str, n: int, steps: int, pool: int) -> tuple[float, float, int]:
    """CPU s of the first reset, env-steps/s after it, and the episodes ended."""
    env = gym.make_vec(ENV_ID, num_envs=n, vectorization_mode=mode, robot="point", world_pool=pool)
    _, t_reset = cpu(lambda: env.reset(seed=0))
    actions = np.random.default_rng(0).integers(0, 12, (steps, n))
    out, t_steps = cpu(lambda: [env.step(a) for a in actions])
    env.close()
    ends = int(sum(r[2].sum() + r[3].sum() for r in out))
    return t_reset, n * steps / t_steps, ends


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--pool", type=int, default=64, help="world_pool (0: a fresh world per reset)")
    args = ap.parse_args()
    steps = (50, 30) if args.quick else (200, 100)
    print(f"cores {os.cpu_count()}, load average {os.getloadavg()[0]:.1f} at start, world_pool {args.pool}")
    _, t_pool = cpu(lambda: [pooled(POOL_SEED + k) for k in range(args.pool)])
    print(f"building the pool of {args.pool} worlds (once per process): {t_pool:.2f} cpu s")
    print("| env | num_envs x steps | first reset cpu s | env-steps/s | episodes ended |")
    print("| --- | ---: | ---: | ---: | ---: |")
    rates = {}
    for mode, n, k in (("vector_entry_point", 64, steps[0]), ("sync", 8, steps[1])):
        t_reset, rates[mode], ends = measure(mode, n, k, args.pool)
        print(f"| {mode} | {n} x {k} | {t_reset:.2f} | {rates[mode]:,.0f} | {ends} |")
    print(f"ratio native / sync: {rates['vector_entry_point'] / rates['sync']:.1f}x")
    print(f"load average {os.getloadavg()[0]:.1f} at the end")


if __name__ == "__main__":
    main()
