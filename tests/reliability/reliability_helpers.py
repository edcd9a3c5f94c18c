"""Shared pieces of the reliability tests: a small world, the CLI in-process, one-line errors
(a module of its own name, so no other folder's conftest.py can shadow it)."""
import sys
from pathlib import Path

import pytest

from bulletnav.cli import main as _main

BULLETNAV = str(Path(sys.executable).with_name("bulletnav"))

WORLD = """name = "duo"
arena = [4.0, 3.0]
[[box]]
center = [2.0, 1.5]
size = [0.4, 0.8, 0.6]
[[task]]
start = [0.5, 1.5, 0.0]
goal = [3.5, 1.6]
[[task]]
start = [0.5, 0.6, 0.0]
goal = [3.5, 2.4]
"""
POINT_TEACHER = ["--navigator", "teacher", "--robot", "point", "--sonar", "ideal"]


def cli(argv) -> int:
    """Exit code of `bulletnav argv` in-process (argparse errors exit via SystemExit)."""
    try:
        return _main([str(a) for a in argv])
    except SystemExit as stop:
        return stop.code


def one_error_line(err: str) -> str:
    """stderr must be exactly one non-empty line, no traceback; return it."""
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


@pytest.fixture()
def world(tmp_path):
    path = tmp_path / "duo.toml"
    path.write_text(WORLD)
    return str(path)
