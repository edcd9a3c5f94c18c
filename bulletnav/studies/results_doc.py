"""The paper's tables in a markdown document, each between its own markers.

`bulletnav paper --markdown docs/results.md` puts every table it computed
between

    <!-- bulletnav paper --table N: begin -->
    ...
    <!-- bulletnav paper --table N: end -->

replacing what stood there and leaving the rest of the document as it was,
so prose around the tables survives a regeneration. A table without markers
is appended at the end; a file that does not exist yet gets the tables alone.
"""
from __future__ import annotations

import re

from bulletnav.errors import UserError


def begin_marker(number: str) -> str:
    return f"<!-- bulletnav paper --table {number}: begin -->"


def end_marker(number: str) -> str:
    return f"<!-- bulletnav paper --table {number}: end -->"


def block(number: str, markdown: str) -> str:
    """One table's markdown between its markers (no trailing newline)."""
    return f"{begin_marker(number)}\n{markdown.strip()}\n{end_marker(number)}"


def splice(document: str, tables: dict[str, str], where: str = "document") -> str:
    """`document` with each table's block replaced (or appended when it has none)."""
    for number, markdown in sorted(tables.items()):
        pattern = re.compile(re.escape(begin_marker(number)) + r"\n.*?" + re.escape(end_marker(number)), re.S)
        matches = list(pattern.finditer(document))
        found = len(matches)
        if found > 1:
            raise UserError(f"{where}: table {number} has {found} marked blocks; expected at most one")
        new = block(number, markdown)
        if found:
            start, stop = matches[0].span()
            document = document[:start] + new + document[stop:]
        else:
            document = (document.rstrip("\n") + "\n\n" if document.strip() else "") + new + "\n"
    return document
