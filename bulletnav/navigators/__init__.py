"""Navigators: the one thing that decides. See base.py for the protocol."""
