"""The fixed-order arithmetic of core/fixed.py and nets/fixed.py (issue 24): results that
no summation order, vector width or fused multiply-add can change."""
import math

import numpy as np
import torch

from bulletnav.core import fixed as core_fixed
from bulletnav.nets import fixed


def test_torch_exp_is_numpy_exp_bit_for_bit_and_within_an_ulp_of_math():
    x = np.random.default_rng(0).uniform(-40, 40, 20000)
    ours = core_fixed.exp(x)
    assert np.array_equal(fixed.exp(torch.from_numpy(x)).numpy(), ours)
    exact = np.array([math.exp(v) for v in x])
    assert np.all(np.abs(ours - exact) <= np.spacing(exact))


def test_a_product_has_the_same_bits_whatever_order_the_inner_sum_takes():
    rng = np.random.default_rng(1)
    a, b = rng.normal(size=(30, 500)) * 10.0 ** rng.integers(-3, 3, 500), rng.normal(size=(500, 7))
    order = rng.permutation(500)
    ab = fixed.mm(torch.from_numpy(a), torch.from_numpy(b)).numpy()
    shuffled = fixed.mm(torch.from_numpy(a[:, order].copy()), torch.from_numpy(b[order].copy())).numpy()
    assert np.array_equal(ab, shuffled)  # a plain a @ b differs here in the last bits
    assert np.allclose(ab, a @ b, rtol=1e-13, atol=1e-13 * np.abs(a) @ np.abs(b))


def test_a_factor_split_once_gives_the_same_product():
    rng = np.random.default_rng(2)
    x, w = torch.from_numpy(rng.normal(size=(64, 25))), torch.from_numpy(rng.normal(size=(25, 6)))
    assert torch.equal(fixed.mm(fixed.split(x, fixed.bits_for(25)), w), fixed.mm(x, w))


def test_a_batch_row_gets_the_bits_of_that_row_alone():
    rng = np.random.default_rng(3)
    w, xs = rng.normal(size=(18, 36)), rng.normal(size=(9000, 36))  # over CHUNK rows
    batch = core_fixed.dot_rows(w, xs)
    assert all(np.array_equal(batch[i], core_fixed.dot_rows(w, xs[i])) for i in (0, 4095, 4096, 8999))
    assert np.array_equal(core_fixed.sigmoid(batch)[17], core_fixed.sigmoid(batch[17]))


def test_a_rotation_is_two_products_and_a_sum_unfused():
    p, c, s = np.array([[0.3, -1.7], [2.5, 0.1]]), math.cos(0.7), math.sin(0.7)
    got = core_fixed.rotate(p, c, s)
    assert got.tolist() == [[x * c - y * s, x * s + y * c] for x, y in p.tolist()]
