"""Make every output that is promised byte-identical, small, into one folder (issue 24).

    python tests/reliability/cross_cpu_outputs.py OUT [--full]

tests/reliability/test_cross_cpu.py runs this twice in subprocesses, once as usual and
once with the vector kernels narrowed (NARROWED below), and compares the files byte for
byte. probe.json says which kernels the process really got. --full adds the full-size
outputs (`paper --table 1`, `lab`), for the slow variant of the test.
"""
from __future__ import annotations

import contextlib
import ctypes
import glob
import importlib.util
import json
import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
WORLD = ROOT / "tests" / "fixtures" / "duo.toml"

# What "narrowed" sets: torch's ATen kernels to the default (no AVX2/AVX-512) build, numpy's
# dispatch to its X86_V2 baseline (X86_V3 = AVX2/FMA3, X86_V4 and AVX512_ICL = AVX-512:
# numpy.show_runtime() names them), numpy's OpenBLAS to its oldest kernels, torch's MKL to
# its conditional-numerical-reproducibility path and SSE4.2, torch's oneDNN to SSE4.1.
NARROWED = {"ATEN_CPU_CAPABILITY": "default", "NPY_DISABLE_CPU_FEATURES": "X86_V3 X86_V4 AVX512_ICL",
            "OPENBLAS_CORETYPE": "Prescott", "MKL_CBWR": "COMPATIBLE", "MKL_ENABLE_INSTRUCTIONS": "SSE4_2",
            "ONEDNN_MAX_CPU_ISA": "SSE41"}


def probe() -> dict:
    """The vector kernels this process runs: numpy's dispatched features, torch's ATen
    capability, the OpenBLAS core numpy's BLAS picked."""
    import numpy as np
    import torch
    from numpy._core._multiarray_umath import __cpu_features__ as features

    found = sorted(k for k in ("X86_V3", "X86_V4", "AVX512_ICL", "AVX512_SPR") if features.get(k))
    libs = glob.glob(str(Path(np.__file__).parents[1] / "numpy.libs" / "libscipy_openblas*"))
    core = None
    if libs:
        corename = ctypes.CDLL(libs[0]).scipy_openblas_get_corename64_
        corename.restype = ctypes.c_char_p
        core = corename().decode()
    return {"numpy_features": found, "torch_capability": torch.backends.cpu.get_cpu_capability(),
            "openblas_core": core}


def _cli(argv: list[str], stdout: Path | None = None, ok: tuple[int, ...] = (0,)) -> None:
    """bulletnav in this process; with `stdout`, fd 1 (where --json goes) into that file;
    `ok`: the exit codes that are no failure (`run` exits 1 when the goal is not reached)."""
    from bulletnav.cli import main

    with contextlib.ExitStack() as stack:
        if stdout is not None:
            sys.stdout.flush()
            saved = os.dup(1)
            fd = os.open(stdout, os.O_WRONLY | os.O_CREAT | os.O_TRUNC)
            os.dup2(fd, 1)
            os.close(fd)
            stack.callback(lambda: (sys.stdout.flush(), os.dup2(saved, 1), os.close(saved)))
        code = main([str(a) for a in argv])
    if code not in ok:
        raise SystemExit(f"bulletnav {' '.join(map(str, argv))}: exit {code}")


def meshes(out: Path) -> None:
    spec = importlib.util.spec_from_file_location("make_meshes", ROOT / "tools" / "make_meshes.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    for name, (make, title) in module.MESHES.items():
        (out / name).write_text(module.obj_text(make(), title))


def small(out: Path) -> None:
    _cli(["world", "random", "--seed", "3", "--out", out / "world.toml"])
    for kind in ("reactive", "context", "tricycle"):
        _cli(["data", kind, "--size", "3", "--worlds", "1", "--seed", "2", "--out", out / f"data-{kind}.npz"])
    _cli(["data", "context", "--size", "3", "--worlds", "1", "--seed", "2", "--sensor", "analytic",
          "--out", out / "data-context-analytic.npz"])
    for algo in ("rprop", "bpepoch", "bpstoch"):
        _cli(["train", "--net", "reactive", "--algo", algo, "--hidden", "6", "--epochs", "200", "--seed", "1",
              "--data", out / "data-reactive.npz", "--out", out / f"net-reactive-{algo}.safetensors"])
    for kind in ("context", "tricycle"):
        _cli(["train", "--net", kind, "--algo", "rprop", "--hidden", "18", "--epochs", "200", "--seed", "1",
              "--data", out / f"data-{kind}.npz", "--out", out / f"net-{kind}.safetensors"])
    _cli(["run", WORLD, "--navigator", "context", "--dynamics", "bullet", "--sonar", "realistic",
          "--max-steps", "40", "--seed", "4", "--record", "run.rrd", "--json"], out / "run.json", ok=(0, 1))
    recording_content(out / "run.rrd", out / "recording.txt")
    meshes(out)


def recording_content(rrd: Path, text: Path) -> None:
    """A recording's content: every chunk's entity and data without rerun's row ids (its
    bytes hold time-based ids and a random store id: README "Recordings"); the .rrd goes."""
    import rerun as rr

    out = []
    for chunk in rr.chunk.RrdReader(rrd).store().stream():
        batch = chunk.to_record_batch()
        keep = [n for n in batch.schema.names if n != "rerun.controls.RowId"]
        out.append(repr((chunk.entity_path, [(n, batch.column(n).to_pylist()) for n in keep])))
    text.write_text("\n".join(sorted(out)) + "\n")
    rrd.unlink()


def full(out: Path) -> None:
    _cli(["paper", "--table", "1", "--json", "--no-progress", "--workers", "1"], out / "table1.json")
    _cli(["lab", "--json", "--no-progress", "--workers", "1", "--out", out / "lab"], out / "lab.json")


def main(argv: list[str]) -> int:
    """Every path relative to OUT (the paths go into the weights' metadata)."""
    Path(argv[0]).mkdir(parents=True, exist_ok=True)
    os.chdir(argv[0])
    out = Path()
    (out / "probe.json").write_text(json.dumps(probe(), sort_keys=True))
    small(out)
    if "--full" in argv:
        full(out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
