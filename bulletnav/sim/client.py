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
def _quiet_stdout(to_null: bool = False) -> Iterator[None]:
    """PyBullet prints from C (a build banner at import, "argv[0]=" at each
    connect): keep it off stdout (fd 1), sending it to stderr or, for the
    per-connect chatter that would litter progress bars, to /dev/null."""
    sys.stdout.flush()
    saved = os.dup(1)
    target = os.open(os.devnull, os.O_WRONLY) if to_null else os.dup(2)
    os.dup2(target, 1)
    os.close(target)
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
    with _quiet_stdout(to_null=True):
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
