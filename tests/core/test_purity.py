"""bulletnav.core is the pure layer: numpy and stdlib only.

Two checks: every module under bulletnav.core imports in a fresh interpreter
where pybullet, torch, rerun and matplotlib cannot be imported at all; and
no file in bulletnav/core names them in an import statement (which also
catches an import hidden inside a function or a try/except).
New core modules are picked up automatically.
"""
from __future__ import annotations

import ast
import json
import subprocess
import sys
from pathlib import Path

import bulletnav.core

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
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    report = json.loads(done.stdout.strip().splitlines()[-1])
    assert report["leaked"] == []
    expected = {"bulletnav.core." + p.stem for p in CORE_DIR.glob("*.py") if p.stem != "__init__"}
    assert expected <= set(report["modules"])  # every file was really imported


def _imported_names(tree: ast.AST):
    """Module names in import statements and importlib.import_module("...") calls."""
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            yield from (alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            yield node.module
        elif (isinstance(node, ast.Call) and node.args and isinstance(node.args[0], ast.Constant)
              and getattr(node.func, "attr", getattr(node.func, "id", "")) in ("import_module", "__import__")):
            yield str(node.args[0].value)


def test_no_core_file_names_a_heavy_library():
    files = sorted(CORE_DIR.rglob("*.py"))
    assert len(files) > 3
    offenders = [f"{path.relative_to(CORE_DIR.parent)}: imports {name}"
                 for path in files
                 for name in _imported_names(ast.parse(path.read_text(), str(path)))
                 if name.partition(".")[0] in FORBIDDEN]
    assert offenders == []
