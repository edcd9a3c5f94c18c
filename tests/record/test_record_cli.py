"""`bulletnav run WORLD --record FILE.rrd` end to end: PyBullet tricycle, real sonar, the shipped 36-18-7 net."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import rerun as rr

from bulletnav.cli import main
from bulletnav.resources import worlds_dir
from patience import HUNG

RERUN_CLI = Path(sys.executable).with_name("rerun")


def test_run_records_world_robot_odometry_sonar_net(tmp_path, capfd):
    out = tmp_path / "x.rrd"
    code = main(["run", str(worlds_dir() / "lab-1-scattered.toml"), "--task", "0",
                 "--record", str(out), "--json"])
    assert code in (0, 1)
    run = json.loads(capfd.readouterr().out)
    done = subprocess.run([str(RERUN_CLI), "rrd", "verify", str(out)], capture_output=True, text=True,
                          timeout=HUNG)
    assert done.returncode == 0 and "1 file verified" in done.stdout + done.stderr
    chunks = list(rr.chunk.RrdReader(out).store().stream())
    paths = {c.entity_path.lstrip("/") for c in chunks}
    for prefix in ("world/objects/", "world/robot/pal_kar_tricycle/", "world/robot/sonar/",
                   "world/odometry/", "net/inputs", "net/context", "net/outputs"):
        assert any(p.startswith(prefix) for p in paths), prefix
    arcs = [c for c in chunks if c.entity_path == "/world/robot/sonar/arcs" and not c.is_static]
    assert sum(c.num_rows for c in arcs) == run["steps"]
    assert list(tmp_path.iterdir()) == [out]  # no temporary file left behind
