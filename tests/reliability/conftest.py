"""The `world` fixture for the reliability tests (helpers in reliability_helpers.py)."""
from reliability_helpers import world  # noqa: F401  (a fixture pytest finds here)
