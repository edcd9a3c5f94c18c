"""Elementwise atan2, hypot and tan by Python's math module (the C library), over arrays.

The per-episode path computes goal directions, goal distances and curvatures
with `math`; numpy's vectorised atan2, hypot and tan differ from it in the
last bit on a few per cent of arguments (measured 2026-12-15: 7.8 %, 0.6 %,
0.6 % of 1e5 draws), and a last bit can flip a near tie of the net's outputs.
A list comprehension over a batch of 64 costs about 10 us.
"""
from __future__ import annotations

import math

import numpy as np

from bulletnav.core.arrays import FloatArray


def atan2(y: FloatArray, x: FloatArray) -> FloatArray:
    return np.array([math.atan2(a, b) for a, b in zip(y.tolist(), x.tolist(), strict=True)], float)


def hypot(x: FloatArray, y: FloatArray) -> FloatArray:
    return np.array([math.hypot(a, b) for a, b in zip(x.tolist(), y.tolist(), strict=True)], float)


def exp(x: FloatArray) -> FloatArray:
    """numpy's exp runs AVX-512 (SVML), AVX2 or C-library code by CPU (issue 24)."""
    x = np.asarray(x, float)
    return np.array([math.exp(a) for a in x.ravel().tolist()], float).reshape(x.shape)


def tan(x: FloatArray) -> FloatArray:
    return np.array([math.tan(a) for a in x.tolist()], float)
