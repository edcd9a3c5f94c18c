"""PyBullet client: DIRECT by default, deterministic settings, banner off stdout.

Every simulation owns one BulletClient and passes it down explicitly (as
bullet3's racecar does); there is no module-level client, so two simulations
in one process never interfere.
"""
from __future__ import annotations

import contextlib
import os
import sys
from typing import Iterator

PHYSICS_DT = 1.0 / 240.0  # [s] PyBullet's default step, kept for stable contacts


@contextlib.contextmanager
def _quiet_stdout() -> Iterator[None]:
    """PyBullet prints its build banner from C; keep it off stdout (fd 1)."""
    sys.stdout.flush()
    saved = os.dup(1)
    os.dup2(2, 1)
    try:
        yield
    finally:
        os.dup2(saved, 1)
        os.close(saved)


def _import_pybullet():
    with _quiet_stdout():
        import pybullet  # noqa: F401  (banner printed here, once per process)
        from pybullet_utils import bullet_client
    return pybullet, bullet_client


def display_available() -> bool:
    """p.connect(p.GUI) without a display ends the whole process: check first."""
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def connect(gui: bool = False, physics_dt: float = PHYSICS_DT):
    """A new BulletClient (DIRECT unless gui and a display is present)."""
    p, bullet_client = _import_pybullet()
    mode = p.GUI if gui and display_available() else p.DIRECT
    with _quiet_stdout():
        client = bullet_client.BulletClient(connection_mode=mode)
    client.resetSimulation()
    client.setGravity(0.0, 0.0, -9.81)
    client.setTimeStep(physics_dt)
    # Fixed solver settings: same inputs, same trajectory.
    client.setPhysicsEngineParameter(deterministicOverlappingPairs=1)
    return client


def pybullet_module():
    """The pybullet module (for constants), imported quietly."""
    return _import_pybullet()[0]
