"""Navigators: the one thing that decides. See base.py for the protocol.

Importing the package imports every navigator module, so each registers itself
(registry.py) before anyone reads the registry; the import order below is the
registration order, and so the order of the --navigator choices.
"""
from bulletnav.navigators import neural, teacher, classical, vfh, occupancy, oracle, shielded  # noqa: I001 (order: see above)

__all__ = ["neural", "teacher", "classical", "vfh", "occupancy", "oracle", "shielded"]
