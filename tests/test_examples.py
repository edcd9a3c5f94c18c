"""The examples run as a new user runs them: a fresh Python in an empty folder."""
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("lines", [15])
def test_the_notebook_runs_its_navigator_and_records_the_episode(tmp_path, lines):
    script = ROOT / "examples" / "notebook.py"
    assert len(script.read_text().splitlines()) <= lines
    done = subprocess.run([sys.executable, str(script)], cwd=tmp_path, capture_output=True, text=True, timeout=300,
                          env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"})
    assert done.returncode == 0, done.stderr
    outcome, steps, *_ = done.stdout.split()
    assert outcome in ("success", "collision", "failure") and int(steps) > 0
    rrd = (tmp_path / "notebook.rrd").read_bytes()
    assert len(rrd) > 10_000 and rrd[:4] == b"RRF2"
