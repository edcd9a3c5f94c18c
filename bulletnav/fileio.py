"""Writing results safely, for every layer (stdlib only, below core/sim/nets/cli).

Atomic writes (temporary file in the same folder, then rename) so that nothing
is ever half-written, and JSON without NaN/inf or numpy scalars, with sorted
keys, so that the same inputs give the same bytes.
"""
from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Any


def json_safe(value: Any) -> Any:
    """JSON has no NaN/inf (they become null); numpy scalars become Python numbers."""
    if isinstance(value, dict):
        return {str(k): json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_safe(v) for v in value]
    if hasattr(value, "item") and not isinstance(value, (str, bytes)):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def dumps_json(doc: Any, indent: int | None = 2) -> str:
    """One JSON document, sorted keys; a trailing newline when indented."""
    text = json.dumps(json_safe(doc), sort_keys=True, indent=indent)
    return text + "\n" if indent is not None else text


def atomic_write_bytes(path: str | Path, data: bytes) -> None:
    """Write via a temporary file and rename: nothing half-written."""
    p = Path(path)
    tmp = p.with_name(f".{p.name}.tmp{os.getpid()}")
    try:
        tmp.write_bytes(data)
        os.replace(tmp, p)
    finally:
        if tmp.exists():
            tmp.unlink()


def atomic_write_text(path: str | Path, text: str) -> None:
    atomic_write_bytes(path, text.encode("utf-8"))
