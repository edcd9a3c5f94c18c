"""`bulletnav world check FILE... [--json]`: validate world files (docs/spec.md §1).

Human output: one line per problem on stderr (they are errors in the input),
`ok FILE: ...` for each valid file on stdout (on stderr under --json). FILE is
a world file or the name of a shipped world, as `bulletnav run` takes.
Exit 0 when every file is valid, 2 otherwise (bad input).
--json: {"valid": bool, "files": [{"file", "valid", "errors", "boxes",
"cylinders", "meshes", "tasks"}]}; the counts are null for an invalid file.
"""
from __future__ import annotations

import sys

from bulletnav.cli.common import EXIT_BAD_INPUT, EXIT_OK, emit_json, say
from bulletnav.core.world.loader import inspect_world, world_path
from bulletnav.errors import printable


def check_file(path: str) -> dict:
    """The JSON entry of one file; never raises for a bad or unreadable file."""
    problems, world = inspect_world(world_path(path))
    counts = ((len(world.boxes), len(world.cylinders), len(world.tasks), len(world.meshes))
              if world is not None else (None, None, None, None))
    return {"file": str(path), "valid": not problems, "errors": problems,
            "boxes": counts[0], "cylinders": counts[1], "tasks": counts[2], "meshes": counts[3]}


def check_command(args) -> int:
    results = [check_file(path) for path in args.files]
    use_json = getattr(args, "json", False)
    for entry in results:
        for line in entry["errors"]:
            sys.stderr.write(line + "\n")
        if entry["valid"]:
            meshes = f"{entry['meshes']} meshes, " if entry["meshes"] else ""
            say(f"ok {printable(entry['file'])}: {entry['boxes']} boxes, "
                f"{entry['cylinders']} cylinders, {meshes}{entry['tasks']} tasks", use_json)
    all_valid = all(entry["valid"] for entry in results)
    if use_json:
        emit_json({"valid": all_valid, "files": results})
    return EXIT_OK if all_valid else EXIT_BAD_INPUT
