"""Weights files: round trip, same bytes, and every kind of bad file -> UserError."""
import json

import numpy as np
import pytest

from bulletnav.errors import UserError
from bulletnav.nets import weights as W
from bulletnav.nets.model import init_weights


def _net(kind="reactive", hidden=6, seed=0):
    return init_weights(W.NetSpec(kind, hidden), seed)


def test_round_trip_keeps_weights_and_metadata(tmp_path):
    net = W.NetWeights(**{**_net().__dict__, "meta": {"algorithm": "rprop", "epochs": 3}})
    path = tmp_path / "n.safetensors"
    W.save_weights(path, net)
    back = W.load_weights(path, "reactive")
    for name in W.TENSORS:
        assert np.array_equal(getattr(back, name), getattr(net, name))
    assert back.meta["algorithm"] == "rprop" and back.meta["architecture"] == [24, 6, 12]
    assert back.spec == net.spec


def test_same_net_same_bytes():
    meta = {"a": 1, "b": "x", "c": [1, 2]}
    blobs = {W.to_bytes(W.NetWeights(**{**_net().__dict__, "meta": dict(meta)})) for _ in range(5)}
    assert len(blobs) == 1


def test_same_seed_same_initial_weights_other_seed_differs():
    assert np.array_equal(_net(seed=4).w1, _net(seed=4).w1)
    assert not np.array_equal(_net(seed=4).w1, _net(seed=5).w1)


@pytest.mark.parametrize("mangle, message", [
    (lambda b: b"hello, not safetensors at all", "not a bulletnav weights file"),
    (lambda b: b[: len(b) // 2], "not a bulletnav weights file"),
    (lambda b: b[:5], "not a bulletnav weights file"),
    (lambda b: b"", "not a bulletnav weights file"),
])
def test_garbage_and_truncated_files_are_user_errors(tmp_path, mangle, message):
    path = tmp_path / "bad.safetensors"
    path.write_bytes(mangle(W.to_bytes(_net())))
    with pytest.raises(UserError, match=message) as info:
        W.load_weights(path, "reactive")
    assert "\n" not in str(info.value) and str(path) in str(info.value)


def test_safetensors_without_our_metadata(tmp_path):
    from safetensors.numpy import save
    path = tmp_path / "plain.safetensors"
    path.write_bytes(save({"w1": np.zeros((6, 24))}))
    with pytest.raises(UserError, match="without bulletnav metadata"):
        W.load_weights(path)


def test_wrong_shapes_are_user_errors(tmp_path):
    from safetensors.numpy import save
    net = _net()
    tensors = net.tensors()
    tensors["w2"] = np.zeros((12, 5))
    meta = json.loads(W.to_bytes(net)[8:8 + int.from_bytes(W.to_bytes(net)[:8], "little")])
    path = tmp_path / "shape.safetensors"
    path.write_bytes(save(tensors, metadata=meta["__metadata__"]))
    with pytest.raises(UserError, match="tensor w2 has shape"):
        W.load_weights(path)


def test_net_that_does_not_fit_the_navigator(tmp_path):
    path = tmp_path / "ctx.safetensors"
    W.save_weights(path, _net("context", 18))
    with pytest.raises(UserError, match="needs a reactive net"):
        W.load_weights(path, "reactive")
    with pytest.raises(UserError, match="needs a tricycle net"):
        W.load_navigator_weights("tricycle", path)


def test_missing_file_and_directory(tmp_path):
    with pytest.raises(UserError, match="no such file"):
        W.load_weights(tmp_path / "nope.safetensors")
    with pytest.raises(UserError, match="cannot read"):
        W.load_weights(tmp_path)


def test_numpy_forward_matches_torch_module():
    import torch

    from bulletnav.nets.model import SigmoidMLP
    net = _net("tricycle", 18, seed=2)
    x = np.random.default_rng(0).normal(size=(5, 36))
    with torch.no_grad():
        ref = SigmoidMLP.from_weights(net)(torch.from_numpy(x)).numpy()
    assert np.allclose(net.forward(x), ref, rtol=0, atol=1e-14)
    assert np.allclose(net.forward(x[0]), ref[0], rtol=0, atol=1e-14)


def test_net_sizes_are_the_papers():
    """24-H-12 reactive, 36-H-12 context, 36-H-7 tricycle: derived from the sector conventions,
    and the dataset's context width (nets/dataset.py) is the same 12."""
    assert W.KIND_SHAPES == {"reactive": (24, 12), "context": (36, 12), "tricycle": (36, 7)}
    assert W.N_CONTEXT == 12 and W.NetSpec("tricycle", 18).label() == "36-18-7"
