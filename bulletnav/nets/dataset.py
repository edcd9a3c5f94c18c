"""Training sets for the nets, from the teachers' datasets (learning/data.py).

A TrainingSet is what the trainer consumes: the net inputs (the 24
transformed ranges, followed for context nets by the 12 context units), the
target activations, and the trajectory id of each pattern, in the order the
patterns were generated (trajectory by trajectory, step by step).

Context nets are trained trajectory-wise, in order, with the context units
set by equation 4 from the *teacher's* motions (the `contexts` array of the
dataset), not from the net's own outputs. Why:
  * the ranges of step i are those of the state the teacher's motion led to;
    a context made from the net's own (different) choices would describe a
    past that did not lead to that state -- inputs that never occur together;
  * F is a filter that keeps only the most active output (point robot) or the
    heading the chosen steering produces (tricycle), so for every pattern the
    net has learnt (its most active output is the teacher's) the two contexts
    are the same; they differ only where the net is wrong, and there the
    teacher's context is the one the target was chosen in;
  * the patterns stay fixed, so RPROP and BPEPOCH see one well-defined error
    surface per epoch (Riedmiller and Braun's method assumes that).
The states where the net's own context leads elsewhere are covered by
dataset aggregation (issue 7 item 6), which runs the net and lets the
teacher label the states it actually visits.

The dataset hash is a SHA-256 over the arrays used (name, dtype, shape,
bytes), not over the .npz file, so it does not depend on zip details.
"""
from __future__ import annotations

import hashlib
import io
import json
import math
import zipfile
import zlib
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from bulletnav.errors import UserError
from bulletnav.nets.weights import KIND_SHAPES, N_CONTEXT, FloatArray

if TYPE_CHECKING:
    from collections.abc import Mapping

    import numpy.typing as npt

from bulletnav.fileio import read_input_bytes

# [bytes] a dataset's arrays once unzipped (the .npz itself: fileio.MAX_INPUT_BYTES); a
# zip bomb of 10 MB would otherwise unpack to gigabytes
MAX_UNPACKED_BYTES = 100 * 1000 * 1000
MAX_KEY = 64  # [characters] of an array's name in an .npz file
MAX_DIMS = 3  # an array of a dataset has at most this many dimensions (pose: 2)
DTYPE_KINDS = "biufU"  # bool, ints, floats, text (the metadata): no objects, no raw bytes
FLOAT_ARRAYS = ("inputs", "targets", "contexts")  # finite floating point; targets in [0, 1]


@dataclass(frozen=True)
class TrainingSet:
    kind: str  # "reactive" | "context" | "tricycle"
    inputs: FloatArray  # (N, n_in) transformed ranges [m] (+ context units)
    targets: FloatArray  # (N, n_out) target activations in [0, 1]
    trajectory: npt.NDArray[np.int64]  # (N,) int trajectory id, non-decreasing in dataset order
    sha256: str = ""
    info: dict[str, Any] = field(default_factory=dict, compare=False)  # max_range, source, ...

    def __post_init__(self) -> None:
        n_in, n_out = KIND_SHAPES[self.kind]
        n = len(self.inputs)
        if self.inputs.shape != (n, n_in) or self.targets.shape != (n, n_out) or n == 0:
            raise ValueError(f"a {self.kind} training set needs (N, {n_in}) inputs and (N, {n_out}) "
                             f"targets, got {self.inputs.shape} and {self.targets.shape}")
        if self.trajectory.shape != (n,):
            raise ValueError(f"trajectory ids must be (N,), got {self.trajectory.shape}")
        for name in ("inputs", "targets"):
            if not np.all(np.isfinite(getattr(self, name))):
                raise ValueError(f"{name} hold NaN or inf (context nets: or their contexts)"
                                 if name == "inputs" else "targets hold NaN or inf")
        if self.targets.min() < 0 or self.targets.max() > 1:
            raise ValueError(f"targets must lie in [0, 1] (they are activations), got "
                             f"{self.targets.min():g}..{self.targets.max():g}")

    @property
    def patterns(self) -> int:
        return len(self.inputs)

    @property
    def trajectories(self) -> int:
        return int(len(np.unique(self.trajectory)))


def arrays_hash(arrays: Mapping[str, npt.NDArray[Any]]) -> str:
    digest = hashlib.sha256()
    for name in sorted(arrays):
        a = np.ascontiguousarray(arrays[name])
        digest.update(f"{name}|{a.dtype.str}|{a.shape}|".encode())
        digest.update(a.tobytes())
    return digest.hexdigest()


def from_arrays(kind: str, inputs: npt.ArrayLike, targets: npt.ArrayLike, contexts: npt.ArrayLike | None = None,
                trajectory: npt.ArrayLike | None = None, info: Mapping[str, Any] | None = None) -> TrainingSet:
    """Assemble a training set; context nets get their contexts appended."""
    if kind not in KIND_SHAPES:
        raise ValueError(f"net kind must be one of {sorted(KIND_SHAPES)}: {kind!r}")
    x = np.asarray(inputs, np.float64)
    t = np.asarray(targets, np.float64)
    traj = np.zeros(len(x), np.int64) if trajectory is None else np.asarray(trajectory, np.int64)
    used = {"inputs": x, "targets": t, "trajectory": traj}
    if kind != "reactive":
        if contexts is None:
            raise ValueError(f"a {kind} net needs the dataset's contexts")
        used["contexts"] = np.asarray(contexts, np.float64)
        if used["contexts"].shape != (len(x), N_CONTEXT):
            raise ValueError(f"contexts must be (N, {N_CONTEXT}), got {used['contexts'].shape}")
        x = np.concatenate([x, used["contexts"]], axis=1)
    return TrainingSet(kind, x, t, traj, arrays_hash(used), dict(info or {}))


def load_npz(path: str | Path, kind: str, option: str = "--data") -> TrainingSet:
    """Read a dataset file written by `bulletnav data` (learning/data.py)."""
    p = Path(path)
    arrays = _read_arrays(p, f"{option} {p}")
    meta = _metadata(arrays, f"{option} {p}")
    if meta.get("kind", kind) != kind:
        raise UserError(f"{option} {p}: a {meta['kind']} dataset, --net {kind} needs a {kind} one")
    missing = [k for k in _required(kind) if k not in arrays]
    if missing:
        raise UserError(f"{option} {p}: missing arrays {missing} (has {sorted(arrays)})")
    _check_dtypes(arrays, f"{option} {p}")
    info: dict[str, Any] = {"source": str(p)}
    if isinstance(meta.get("max_range"), (int, float)):
        info["max_range"] = float(meta["max_range"])
    try:
        return from_arrays(kind, arrays["inputs"], arrays["targets"], arrays.get("contexts"),
                           arrays.get("trajectory"), info)
    except ValueError as err:
        raise UserError(f"{option} {p}: {err}") from None


def _read_arrays(p: Path, source: str) -> dict[str, np.ndarray]:
    """The arrays of an .npz file (a regular file of at most 10 MB, no pickles)."""
    try:
        buf = io.BytesIO(read_input_bytes(p))
    except FileNotFoundError:
        raise UserError(f"{source}: no such file") from None
    except OSError as err:
        raise UserError(f"{source}: cannot read ({err.strerror or err})") from None
    return read_npz(buf, source)


def read_npz(buf: io.BytesIO, source: str) -> dict[str, npt.NDArray[Any]]:
    """The arrays of .npz bytes, each member checked before it is read: named NAME.npy with
    NAME a plain key, an .npy header (magic, version, dtype, shape), no objects (nothing
    unpickled); any other member is a UserError naming it."""
    if not zipfile.is_zipfile(buf):
        raise UserError(f"{source}: not an .npz dataset (not a zip archive)")
    try:
        _check_unpacked_size(buf, source)
        with zipfile.ZipFile(buf) as zf:
            return dict(_member(zf, info, source) for info in zf.infolist())
    except (OSError, ValueError, EOFError, zipfile.BadZipFile, zlib.error) as err:
        raise UserError(f"{source}: not a readable .npz dataset ({err})") from None


def _member(zf: zipfile.ZipFile, info: zipfile.ZipInfo, source: str) -> tuple[str, npt.NDArray[Any]]:
    name = info.filename
    key = name[:-len(".npy")] if name.endswith(".npy") else ""
    if not (key.isidentifier() and key.isascii() and len(key) <= MAX_KEY):
        raise UserError(f"{source}: member {name!r} is not an array (expected NAME.npy, NAME a plain "
                        f"key of at most {MAX_KEY} characters)")
    with zf.open(info) as f:
        try:
            version = np.lib.format.read_magic(f)
            shape, _, dtype = (np.lib.format.read_array_header_1_0(f) if version == (1, 0)
                               else np.lib.format.read_array_header_2_0(f))
        except ValueError as err:
            raise UserError(f"{source}: member {name!r} is not an .npy array ({err})") from None
    if dtype.hasobject or dtype.kind not in DTYPE_KINDS:
        raise UserError(f"{source}: member {name!r} has dtype {dtype}, expected numbers, bools or text")
    if len(shape) > MAX_DIMS:
        raise UserError(f"{source}: member {name!r} has {len(shape)} dimensions, at most {MAX_DIMS}")
    if math.prod(shape) * dtype.itemsize > info.file_size:
        raise UserError(f"{source}: member {name!r}: its header claims shape {shape} of {dtype}, "
                        f"more than its {info.file_size:,} bytes hold")
    with zf.open(info) as f:
        return key, np.lib.format.read_array(f, allow_pickle=False)


def _check_unpacked_size(buf: io.BytesIO, source: str) -> None:
    with zipfile.ZipFile(buf) as zf:
        total = sum(info.file_size for info in zf.infolist())
    if total > MAX_UNPACKED_BYTES:
        raise UserError(f"{source}: arrays of {total:,} bytes unpacked, over the "
                        f"{MAX_UNPACKED_BYTES / 1e6:g} MB limit for a dataset")
    buf.seek(0)


def _check_dtypes(arrays: Mapping[str, npt.NDArray[Any]], source: str) -> None:
    """inputs, targets, contexts: floating point (not complex, dates, strings);
    trajectory ids: integers."""
    for name in FLOAT_ARRAYS:
        if name in arrays and arrays[name].dtype.kind != "f":
            raise UserError(f"{source}: array {name!r} has dtype {arrays[name].dtype}, "
                            "expected floating point")
    if "trajectory" in arrays and arrays["trajectory"].dtype.kind not in "iu":
        raise UserError(f"{source}: array 'trajectory' has dtype {arrays['trajectory'].dtype}, "
                        "expected integers")


def _metadata(arrays: Mapping[str, npt.NDArray[Any]], source: str) -> dict[str, Any]:
    """The dataset's JSON metadata (learning/data.py), {} when absent."""
    if "metadata" not in arrays:
        return {}
    try:
        meta = json.loads(str(arrays["metadata"]))
    except ValueError:
        raise UserError(f"{source}: array 'metadata' is not JSON") from None
    return meta if isinstance(meta, dict) else {}


def _required(kind: str) -> tuple[str, ...]:
    return ("inputs", "targets") if kind == "reactive" else ("inputs", "targets", "contexts")
