"""exp and the logistic sigmoid from IEEE basic operations only: the same bits on every CPU.

numpy's exp (and log, tan, arctan2, power, tanh ...) runs a different SIMD implementation
per CPU (AVX-512 SVML, AVX2, the C library), and they differ in the last bit (measured
2026-12-25, docs/decisions.md, issue 24). This exp is a fixed sequence of +, -, *, rint
and an exponent put together from integer bits; each of those is exactly rounded by IEEE
754 whatever the vector width, so the result cannot depend on the CPU:

    exp(x) = 2^k * p(r),  k = rint(x / ln 2),  r = x - k ln 2 (ln 2 in two parts, Cody-Waite)

with p the degree-13 Taylor polynomial of e^r on |r| <= ln(2)/2, by Horner (truncation
4e-18 relative; measured error against math.exp <= 1 ulp). nets/fixed.py is the same
sequence in torch, for training's full-batch sigmoid; both take the constants from here.
The numpy forward pass of one input is too small for it (call overhead): `sigmoid` uses
math.exp, as core/batch/libm.py does for atan2, hypot and tan.
"""
from __future__ import annotations

import math

import numpy as np

from bulletnav.core.arrays import FloatArray

LOG2E = 1.4426950408889634  # 1 / ln 2
LN2_HI = 6.93147180369123816490e-01  # ln 2, top 32 bits: k * LN2_HI is exact for |k| < 2^20
LN2_LO = 1.90821492927058770002e-10  # ln 2 - LN2_HI
X_LIMIT = 708.0  # |x| clipped here: 2^k stays a normal double
CHUNK = 4096  # rows of a batch per product in dot_rows
TAYLOR = tuple(1.0 / math.factorial(n) for n in range(13, -1, -1))  # Horner order: 1/13! ... 1/0!


def exp(x: FloatArray) -> FloatArray:
    """e^x elementwise (float64), the same bits on every CPU."""
    x = np.clip(np.asarray(x, np.float64), -X_LIMIT, X_LIMIT)
    k = np.rint(x * LOG2E)
    r = (x - k * LN2_HI) - k * LN2_LO
    p = np.full_like(r, TAYLOR[0])
    for c in TAYLOR[1:]:
        p *= r
        p += c
    scale = ((k.astype(np.int64) + 1023) << 52).view(np.float64)
    out: FloatArray = p * scale
    return out


def sigmoid(z: FloatArray) -> FloatArray:
    """1 / (1 + e^-z) elementwise by Python's math.exp (the C library; e^-z overflows
    below -709: 0 there), for the nets' numpy forward pass: a few microseconds for one
    input's 25 units where `exp` above takes ~30 numpy calls; a batch gets each row's bits."""
    exp_ = math.exp
    if z.ndim == 1:
        return np.array([1.0 / (1.0 + exp_(-v)) if v > -709.0 else 0.0 for v in z.tolist()])
    out = [1.0 / (1.0 + exp_(-v)) if v > -709.0 else 0.0 for v in z.ravel().tolist()]
    return np.array(out, np.float64).reshape(z.shape)


def rotate(points: FloatArray, c: FloatArray | float, s: FloatArray | float) -> FloatArray:
    """points (..., 2) @ [[c, s], [-s, c]] as x c - y s, x s + y c: two products and one sum
    each, never fused (a BLAS kernel for this 2 x 2 product may fuse them or not by CPU)."""
    x, y = points[..., 0], points[..., 1]
    out: FloatArray = np.stack([x * c - y * s, x * s + y * c], axis=-1)
    return out


def dot_rows(w: FloatArray, x: FloatArray) -> FloatArray:
    """w @ x in a fixed order for a matrix w (m, n) and a vector x (n,), or row by row for a
    batch x (N, n) -> (N, m): exact products, then numpy's pairwise sum along each row
    (plain C, the same order for one row or a batch and on every CPU; BLAS's gemv and gemm
    sum in orders that depend on their CPU kernel and on the shapes)."""
    if x.ndim == 2 and len(x) > CHUNK:  # bound the (N, m, n) products' memory
        return np.concatenate([dot_rows(w, x[i:i + CHUNK]) for i in range(0, len(x), CHUNK)])
    out: FloatArray = np.add.reduce(w * (x if x.ndim == 1 else x[:, None, :]), axis=-1)
    return out
