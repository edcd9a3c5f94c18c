"""bulletnav.core is the pure layer: numpy and stdlib only.

Every module under bulletnav.core imports in a fresh interpreter where
pybullet, torch, rerun and matplotlib cannot be imported at all (new core
modules are picked up automatically). That no core file even names them in
an import statement is checked with the other layer rules in
tests/test_architecture.py.
"""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import bulletnav.core
from patience import HUNG

FORBIDDEN = ("pybullet", "pybullet_utils", "pybullet_data", "torch", "rerun", "matplotlib")
CORE_DIR = Path(bulletnav.core.__file__).resolve().parent

_SCRIPT = """
import importlib, json, pkgutil, sys
FORBIDDEN = set(sys.argv[1].split(","))

class Block:
    def find_spec(self, name, path=None, target=None):
        if name.partition(".")[0] in FORBIDDEN:
            raise ImportError(f"{name} is blocked in the pure layer")
        return None

sys.meta_path.insert(0, Block())
try:
    import torch  # the blocker must work, or this test proves nothing
    sys.exit("blocker did not block torch")
except ImportError:
    pass
import bulletnav.core
names = ["bulletnav.core"]
for info in pkgutil.walk_packages(bulletnav.core.__path__, "bulletnav.core."):
    importlib.import_module(info.name)
    names.append(info.name)
leaked = sorted(m for m in sys.modules if m.partition(".")[0] in FORBIDDEN)
print(json.dumps({"modules": names, "leaked": leaked}))
"""


def test_core_imports_with_heavy_libraries_blocked():
    done = subprocess.run([sys.executable, "-c", _SCRIPT, ",".join(FORBIDDEN)],
                          capture_output=True, text=True, timeout=HUNG)
    assert done.returncode == 0, done.stderr
    report = json.loads(done.stdout.strip().splitlines()[-1])
    assert report["leaked"] == []
    expected = {".".join(("bulletnav.core", *p.relative_to(CORE_DIR).with_suffix("").parts))
                for p in CORE_DIR.rglob("*.py") if p.stem != "__init__"}
    assert expected <= set(report["modules"])  # every file was really imported
