"""Errors a user can cause. The CLI turns them into one line and exit code 2.

one_line(text) is how every message reaches the terminal: whitespace runs
(newlines included) become one space, and every other character that is not
printable (ESC of an ANSI sequence, BEL, CSI, a bidi override, NUL) is shown
escaped as Python shows it in a repr (\\x1b, \\u202e), so text read from a
user's file (a world or object name, a URDF link, a mesh file name, a
suite.csv field) can neither colour, move nor clear the terminal.
"""


class UserError(Exception):
    """Bad input (file, option, value). str(err) is the whole one-line message."""


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised like Ctrl-C's KeyboardInterrupt so that the same clean-up runs
    (workers stopped, results journal intact); the CLI exits 143."""


def printable(text: str) -> str:
    """text with each non-printable character escaped as in a repr (\\x1b, \\x07, \\u202e)."""
    if text.isprintable():
        return text
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)


def one_line(text: str) -> str:
    """A message as one printable terminal line (module docstring)."""
    return printable(" ".join(text.split()))
