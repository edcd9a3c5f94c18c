"""Errors a user can cause. The CLI turns them into one line and exit code 2."""


class UserError(Exception):
    """Bad input (file, option, value). str(err) is the whole one-line message."""
