"""Shipped weights (see each file's metadata for the command that made it)."""
