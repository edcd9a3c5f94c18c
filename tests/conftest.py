"""Test-wide set-up: tests/ on the import path, so test helpers shared across folders
(exit_code.py, patience.py) import by name, as each folder's own helpers already do;
hypothesis's profile."""
import sys
from pathlib import Path

from hypothesis import HealthCheck, settings

sys.path.insert(0, str(Path(__file__).resolve().parent))

# hypothesis's own clock (issue 24): no example deadline (200 ms) and no too_slow health
# check anywhere, since both fail on a busy host; a test's @settings adds to this profile.
settings.register_profile("bulletnav", deadline=None, suppress_health_check=[HealthCheck.too_slow])
settings.load_profile("bulletnav")
