"""`bulletnav world random` and `bulletnav world show`.

random: a world by the paper's section 4 rules (core/world/generate.py), written
atomically; the same --seed gives the same bytes. --json prints
{"file", "seed", "boxes", "cylinders", "tasks"}.
show: the world top-down as a PNG, SVG or PDF by the --out extension (plots/world.py);
--json prints {"file", "world", "arena", "out", "format", "boxes", "cylinders", "tasks"}.
"""
from __future__ import annotations

import dataclasses

from bulletnav.cli.common import atomic_write_bytes, atomic_write_text, emit_json, plot_path, say, writable_path
from bulletnav.core.world.generate import RandomWorldConfig, generate_world
from bulletnav.core.world.loader import dump_world, load_world, parse_world, text_problems, world_path
from bulletnav.errors import UserError


def random_text(seed: int, objects: int | None = None) -> str:
    """The TOML text `world random` writes for this seed and object count."""
    try:
        config = RandomWorldConfig()
        if objects is not None:
            config = dataclasses.replace(config, n_objects=objects)
        world = generate_world(seed, config)
    except ValueError as err:
        raise UserError(f"--objects {objects}: {err}" if objects is not None
                        else f"--seed {seed}: {err}") from None
    text = dump_world(world)
    problems = text_problems(text, world.name)
    if problems:  # a generator bug, not the user's fault: say so loudly
        raise RuntimeError(f"generated world fails its own check: {problems[0]}")
    return text


def random_command(args) -> int:
    out = writable_path(args.out, "--out")
    text = random_text(args.seed, args.objects)
    atomic_write_text(out, text)
    world = parse_world(text, str(out))
    say(f"wrote {out}: {len(world.boxes)} boxes, {len(world.cylinders)} cylinders, "
        f"{len(world.tasks)} tasks", bool(getattr(args, "json", False)))
    if getattr(args, "json", False):
        emit_json({"file": str(out), "seed": args.seed, "boxes": len(world.boxes),
                   "cylinders": len(world.cylinders), "tasks": len(world.tasks)})
    return 0


def show_command(args) -> int:
    world = load_world(world_path(args.file))
    out, fmt = plot_path(args.out, "--out")
    from bulletnav.plots.world import render_world
    atomic_write_bytes(out, render_world(world, fmt=fmt))
    say(f"wrote {out}", bool(getattr(args, "json", False)))
    if getattr(args, "json", False):
        emit_json({"file": str(args.file), "world": world.name, "arena": list(world.arena), "out": str(out),
                   "format": fmt, "boxes": len(world.boxes), "cylinders": len(world.cylinders),
                   "tasks": len(world.tasks)})
    return 0
