"""Same seed, same bytes, whatever vector extensions the CPU has (issue 24).

Every promised output (datasets, the nets trained on them by each algorithm, a run and
its recording's content, `world random`, the meshes of tools/make_meshes.py) is made twice in fresh processes by
cross_cpu_outputs.py: once as usual, once with torch's, numpy's, OpenBLAS's, MKL's and
oneDNN's kernels narrowed to the oldest ones they have (cross_cpu_outputs.NARROWED). On an
AVX-512 machine that is the AVX-512 code against SSE code, so a sum whose order follows the
vector width, an SVML exp or a fused multiply-add shows up as a differing byte.
"""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from cross_cpu_outputs import NARROWED

DRIVER = Path(__file__).with_name("cross_cpu_outputs.py")


def _make(out: Path, narrowed: bool, *extra: str) -> dict[str, bytes]:
    env = {k: v for k, v in os.environ.items() if k not in NARROWED or k == "OPENBLAS_CORETYPE"}
    if narrowed:
        env.update(NARROWED)
    proc = subprocess.run([sys.executable, str(DRIVER), str(out), *extra], env=env, capture_output=True,
                          text=True, timeout=1800)
    assert proc.returncode == 0, proc.stderr[-2000:]
    return {p.name: p.read_bytes() for p in sorted(out.iterdir()) if p.is_file()}


def _compare(tmp_path: Path, *extra: str) -> tuple[dict[str, bytes], dict[str, bytes]]:
    usual, narrow = _make(tmp_path / "usual", False, *extra), _make(tmp_path / "narrow", True, *extra)
    assert sorted(usual) == sorted(narrow)
    probe_u, probe_n = json.loads(usual.pop("probe.json")), json.loads(narrow.pop("probe.json"))
    # the narrowing really narrows: no AVX2/AVX-512 dispatch left in numpy, torch at its default
    assert probe_n["numpy_features"] == [] and probe_n["torch_capability"] == "DEFAULT"
    assert probe_n["openblas_core"] in (None, "Katmai", "Prescott")
    if probe_u["torch_capability"] == "DEFAULT" and not probe_u["numpy_features"]:
        pytest.skip("this CPU has no AVX2: the usual kernels are the narrowed ones")
    differ = sorted(name for name in usual if usual[name] != narrow[name])
    assert differ == [], f"differ between {probe_u} and {probe_n}: {differ}"
    return usual, narrow


def test_every_promised_output_is_the_same_bytes_with_narrowed_vector_kernels(tmp_path):
    usual, _ = _compare(tmp_path)
    assert {"world.toml", "data-context.npz", "net-reactive-bpstoch.safetensors", "run.json",
            "recording.txt", "chair.obj"} <= set(usual)
    assert all(len(blob) > 100 for blob in usual.values())


@pytest.mark.slow
def test_table1_and_the_lab_are_the_same_bytes_with_narrowed_vector_kernels(tmp_path):
    """Full size: `paper --table 1 --json` (the 280 patterns, 4000 iterations of each
    algorithm) and `lab --json` (the shipped tricycle net in the 7 lab worlds)."""
    usual, _ = _compare(tmp_path, "--full")
    assert {"table1.json", "lab.json"} <= set(usual)
