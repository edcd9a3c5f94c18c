"""Matrix products and the sigmoid in torch with the same bits on every CPU (issue 24).

torch.mm goes to MKL, whose kernels (and so the order it sums in) depend on the CPU;
torch.sigmoid and torch.sum run ATen kernels built per vector width (DEFAULT, AVX2,
AVX-512), which round differently; `add(alpha=)` may be fused (one rounding) or not.

- `mm`: error-free slice products (Ozaki's splitting). Each factor is cut into 3
  slices of s bits, each on a grid fixed by the largest magnitude left, with s chosen
  so that every product of two slices and every partial sum over the inner dimension
  k is an integer on the grid below 2^53: each slice product is then exact, so
  whatever order, blocking or fusing MKL uses gives the same bits. The 6 leading slice
  products are added in a fixed order; what is dropped is below 2^-3s of the largest
  term (2^-54 for k up to 2^15), about the rounding error of a plain product.
- `sigmoid`: 1 / (1 + e^-z) with core/fixed.py's exp (the same sequence of IEEE basic
  operations, elementwise, so no vector width changes a bit).
"""
from __future__ import annotations

import math

import torch

from bulletnav.core.fixed import LN2_HI, LN2_LO, LOG2E, TAYLOR, X_LIMIT

SLICES = 3
_PAIRS = [(i, j) for i in range(SLICES) for j in range(SLICES) if i + j < SLICES]  # the 6 leading products


def exp(x: torch.Tensor) -> torch.Tensor:
    """e^x elementwise (float64): core/fixed.py's exp, op for op."""
    x = x.clamp(-X_LIMIT, X_LIMIT)
    k = torch.round(x * LOG2E)  # half to even, like np.rint
    r = (x - k * LN2_HI) - k * LN2_LO
    p = torch.full_like(r, TAYLOR[0])
    for c in TAYLOR[1:]:
        p.mul_(r).add_(c)
    return p.mul_(_pow2(k.to(torch.int64)))


def _pow2(n: torch.Tensor) -> torch.Tensor:
    """2^n for integers n in [-1022, 1023], exactly, from the exponent bits."""
    return ((n + 1023) << 52).view(torch.float64)


def sigmoid(z: torch.Tensor) -> torch.Tensor:
    return torch.reciprocal(exp(-z).add_(1.0))


def bits_for(k: int) -> int:
    """Slice width for an inner dimension k: 2 bits + log2(k) < 53, every sum exact."""
    return (53 - max(1, math.ceil(math.log2(max(k, 2)))) - 1) // 2


def split(a: torch.Tensor, bits: int) -> list[torch.Tensor]:
    """a = sum of SLICES slices + a remainder; slice i is a rounded to the grid
    2^(e_i - bits), e_i the exponent of what is left's largest magnitude (|.| < 2^e_i), so
    it holds at most `bits` bits. Adding 0.75 * 2^(e + 53 - bits) and taking it off again
    rounds to that grid (IEEE round to nearest: the same on every CPU)."""
    out, rest = [], a
    for _ in range(SLICES):
        top = float(rest.abs().max()) if rest.numel() else 0.0
        if top == 0.0:
            out.append(torch.zeros_like(a))
            continue
        sigma = 0.75 * 2.0 ** (math.frexp(top)[1] + 53 - bits)
        hi = (rest + sigma) - sigma
        out.append(hi)
        rest = rest - hi
    return out


def mm(a: torch.Tensor | list[torch.Tensor], b: torch.Tensor | list[torch.Tensor]) -> torch.Tensor:
    """a @ b (float64), the same bits on every CPU; a and b either tensors or their
    `split`s (for a factor used in many products) with bits_for(the inner dimension)."""
    k = (a[0] if isinstance(a, list) else a).shape[1]
    sa = a if isinstance(a, list) else split(a, bits_for(k))
    sb = b if isinstance(b, list) else split(b, bits_for(k))
    m = sa[0].shape[0]
    block: dict[tuple[int, int], torch.Tensor] = {}
    for j in range(SLICES):  # one product per right slice: the left slices it meets, stacked
        stacked = torch.mm(torch.cat(sa[:SLICES - j]), sb[j])
        for i in range(SLICES - j):
            block[i, j] = stacked[i * m:(i + 1) * m]
    out = torch.zeros_like(block[0, 0])
    for pair in reversed(_PAIRS):  # smallest terms first, always in this order
        out.add_(block[pair])
    return out
