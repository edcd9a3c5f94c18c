"""bulletnav.core is the pure layer: numpy, the standard library, and the three
libraries named in CORE_MAY_IMPORT, each for one reason.

Two checks. Every import statement in a core file (lazy ones inside functions
too) names the standard library, bulletnav or a key of CORE_MAY_IMPORT, and
every key is still used (a stale allowance fails as a stray import does).
And every module under bulletnav.core imports in a fresh interpreter where
pybullet, torch, rerun and matplotlib cannot be imported at all (new core
modules are picked up automatically); tests/test_architecture.py checks the
other layer rules.
"""
from __future__ import annotations

import ast
import json
import subprocess
import sys
from pathlib import Path

import bulletnav.core
from patience import HUNG

# What core may import beyond the standard library, and why. None of them brings a
# simulator, a GPU framework, a viewer or a plotting backend; the last three are
# imported inside the one function that needs them, so a command that does not
# need them does not pay their import time.
CORE_MAY_IMPORT = {
    "numpy": "the arrays every core module computes with",
    "scipy": "special functions of the acoustic sonar (the piston beam's Bessel J1 and Y1, "
             "sonar/acoustic.py; erf of the specular lobes, sonar/returns.py) and the exact "
             "Euclidean distance transform that inflates obstacles for A* (mapping/plan.py); "
             "the shipped lab and paper results are computed with these numerics",
    "trimesh": "reads and checks the mesh files a world or a URDF may name (OBJ/STL/PLY/OFF, "
               "world/meshes.py)",
    "yourdfpy": "parses the URDF, the one source of the tricycle's dimensions "
                "(robot/urdf_model.py)",
}
FORBIDDEN = ("pybullet", "pybullet_utils", "pybullet_data", "torch", "rerun", "matplotlib")
CORE_DIR = Path(bulletnav.core.__file__).resolve().parent


def _outside_imports() -> dict[str, set[str]]:
    """Top-level names core files import that are neither stdlib nor bulletnav -> the files."""
    found: dict[str, set[str]] = {}
    for path in sorted(CORE_DIR.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                names = [node.module]
            else:
                continue
            for top in {name.partition(".")[0] for name in names}:
                if top not in sys.stdlib_module_names and top not in ("bulletnav", "__future__"):
                    found.setdefault(top, set()).add(path.relative_to(CORE_DIR).as_posix())
    return found


def test_core_imports_exactly_numpy_stdlib_and_the_named_libraries():
    found = _outside_imports()
    assert set(found) == set(CORE_MAY_IMPORT), found
    assert found["trimesh"] == {"world/meshes.py", "mesh_files.py"} and found["yourdfpy"] == {"robot/urdf_model.py"}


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
