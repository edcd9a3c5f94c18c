"""Training by BPEPOCH, BPSTOCH and RPROP (paper section 4, Table 1).

Loss: E = 1/2 sum_k (t_k - o_k)^2 per pattern, as in Rumelhart et al. (1986).
One iteration (= one epoch) is one pass over the whole training set.

- BPEPOCH: one update per epoch from the gradient over all patterns,
  learning rate 0.5, momentum 0.75 (dw <- 0.75 dw - 0.5 g). g is the *mean*
  of the per-pattern gradients: the sum over 280 patterns with a rate of 0.5
  would be 280 stochastic steps taken at once and drives the sigmoids into
  saturation in the first epochs.
- BPSTOCH: one update after each pattern, same rate and momentum, patterns
  presented in dataset order (trajectory order for context nets).
- RPROP (Riedmiller and Braun 1993): each weight has its own step, grown by
  1.2 while the gradient keeps its sign and halved when it flips (the flipped
  gradient then counts as 0), step limits [1e-6, 50], initial step 0.1. This
  is exactly torch.optim.Rprop's rule (sign-only, no weight backtracking).

Each algorithm has two implementations. impl="torch" is the stock one: the
torch module, autograd and torch.optim.Rprop / torch.optim.SGD. impl="lean"
(the default) computes the same updates by hand -- full-batch gradients with
torch matrix ops under no_grad on one flat parameter vector for BPEPOCH and
RPROP; for BPSTOCH, whose 280 tiny updates per epoch are dominated by call
overhead, numpy on single vectors (cheaper per call than torch). Both
run in float64; tests/nets/test_train.py checks they give the same
weights. bench/bench_train.py times both loops against the 2 s budget for
4000 RPROP iterations of 24-6-12 on 280 patterns (docs/benchmarks.md).
"""
from __future__ import annotations

import time
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import torch

from bulletnav.core.fixed import dot_rows, sigmoid
from bulletnav.nets import fixed
from bulletnav.nets.measures import Errors, error_measures
from bulletnav.nets.model import DTYPE, SigmoidMLP
from bulletnav.nets.weights import TENSORS, FloatArray, NetWeights

ALGOS = ("rprop", "bpepoch", "bpstoch")
IMPLS = ("lean", "torch")
RPROP_STEP0 = 0.1  # initial update value Delta_0 (Riedmiller and Braun 1993)
RPROP_ETAS = (0.5, 1.2)  # (eta-, eta+)
RPROP_STEP_LIMITS = (1e-6, 50.0)


@dataclass(frozen=True)
class TrainConfig:
    algo: str  # "rprop" | "bpepoch" | "bpstoch"
    epochs: int  # iterations (passes over the training set)
    lr: float = 0.5  # BP learning rate (paper)
    momentum: float = 0.75  # BP momentum (paper)
    impl: str = "lean"  # "lean" | "torch"

    def __post_init__(self) -> None:
        if self.algo not in ALGOS:
            raise ValueError(f"algo must be one of {ALGOS}: {self.algo!r}")
        if self.impl not in IMPLS:
            raise ValueError(f"impl must be one of {IMPLS}: {self.impl!r}")
        if self.epochs < 0:
            raise ValueError(f"epochs must be >= 0: {self.epochs}")
        if not (self.lr > 0 and 0 <= self.momentum < 1):
            raise ValueError(f"need lr > 0 and 0 <= momentum < 1: {self.lr}, {self.momentum}")


class Checkpoint(NamedTuple):
    iterations: int
    errors: Errors
    seconds: float  # [s] training time so far (error evaluation excluded)


class TrainResult(NamedTuple):
    net: NetWeights
    checkpoints: list[Checkpoint]
    errors: Errors  # on the training set after the last epoch
    seconds: float  # [s] training time


def train(net: NetWeights, inputs: FloatArray, targets: FloatArray, config: TrainConfig,
          checkpoints: tuple[int, ...] = ()) -> TrainResult:
    """Train a copy of `net` on (N, n_in) inputs and (N, n_out) targets."""
    torch.set_num_threads(1)  # two threads make these tiny nets ~10x slower
    x = np.ascontiguousarray(inputs, dtype=np.float64)
    t = np.ascontiguousarray(targets, dtype=np.float64)
    if x.shape != (len(x), net.spec.n_in) or t.shape != (len(x), net.spec.n_out) or len(x) == 0:
        raise ValueError(f"inputs {x.shape} / targets {t.shape} do not fit a {net.spec.label()} net")
    trainer = _TorchTrainer(net, x, t, config) if config.impl == "torch" else _lean_trainer(net, x, t, config)
    return _run(trainer, net, x, t, config.epochs, checkpoints)


def _run(trainer: _TorchTrainer | _LeanRprop | _LeanBpEpoch | _LeanBpStoch, net: NetWeights,
         x: FloatArray, t: FloatArray, epochs: int, checkpoints: tuple[int, ...]) -> TrainResult:
    marks, done, elapsed = sorted(set(c for c in checkpoints if 0 <= c <= epochs)), [], 0.0
    for i in range(epochs + 1):
        if marks and marks[0] == i:
            marks.pop(0)
            done.append(Checkpoint(i, error_measures(trainer.weights(net).forward(x), t), elapsed))
        if i < epochs:
            start = time.perf_counter()
            trainer.epoch()
            elapsed += time.perf_counter() - start
    final = trainer.weights(net)
    return TrainResult(final, done, error_measures(final.forward(x), t), elapsed)


# ---- lean full-batch trainers: torch matrix ops, one flat parameter vector ----

class _FlatNet:
    """w1, b1, w2, b2 as views into one flat tensor, and the same for gradients."""

    def __init__(self, net: NetWeights, x: FloatArray, t: FloatArray) -> None:
        shapes = net.spec.shapes()
        sizes = [int(np.prod(shapes[n])) for n in TENSORS]
        self.theta = torch.from_numpy(np.concatenate([getattr(net, n).ravel() for n in TENSORS]).copy())
        self.grad = torch.zeros_like(self.theta)
        self.p = self._views(self.theta, shapes, sizes)
        self.g = self._views(self.grad, shapes, sizes)
        self.x, self.t = torch.from_numpy(x), torch.from_numpy(t)
        self.ones = torch.ones(len(x), 1, dtype=DTYPE)
        xa = torch.cat([self.x, self.ones], 1)  # the inputs and a 1 for the bias
        self.x_rows = fixed.split(xa, fixed.bits_for(xa.shape[1]))  # left factor: inner dim n_in + 1
        self.x_cols = fixed.split(xa, fixed.bits_for(len(xa)))  # right factor: inner dim N

    @staticmethod
    def _views(flat: torch.Tensor, shapes: dict[str, tuple[int, ...]], sizes: list[int]) -> dict[str, torch.Tensor]:
        parts = torch.split(flat, sizes)
        return {n: part.view(shapes[n]) for n, part in zip(TENSORS, parts, strict=False)}

    def gradient(self) -> torch.Tensor:
        """self.grad <- dE/dtheta summed over all patterns (backprop by hand), in
        nets/fixed.py's products and sigmoid: the same bits on every CPU. Biases ride as
        a last column of ones; the inputs' slices are cut once."""
        p, g, n_h = self.p, self.g, self.p["b1"].shape[0]
        h = fixed.sigmoid(fixed.mm(self.x_rows, torch.cat([p["w1"], p["b1"][:, None]], 1).T))
        ha = torch.cat([h, self.ones], 1)
        o = fixed.sigmoid(fixed.mm(ha, torch.cat([p["w2"], p["b2"][:, None]], 1).T))
        d2 = (o - self.t).mul_(o).mul_(1.0 - o)
        d1 = fixed.mm(d2, p["w2"]).mul_(h).mul_(1.0 - h)
        gw2, gw1 = fixed.mm(d2.T, ha), fixed.mm(d1.T, self.x_cols)
        g["w2"].copy_(gw2[:, :n_h])
        g["b2"].copy_(gw2[:, n_h])
        g["w1"].copy_(gw1[:, :-1])
        g["b1"].copy_(gw1[:, -1])
        return self.grad

    def weights(self, net: NetWeights) -> NetWeights:
        return NetWeights(net.spec, *(self.p[n].numpy().copy() for n in TENSORS), meta=net.meta)


class _LeanRprop(_FlatNet):
    def __init__(self, net: NetWeights, x: FloatArray, t: FloatArray, config: TrainConfig) -> None:
        super().__init__(net, x, t)
        self.prev = torch.zeros_like(self.theta)
        self.step = torch.full_like(self.theta, RPROP_STEP0)
        self.eta_minus = torch.tensor(RPROP_ETAS[0], dtype=DTYPE)
        self.eta_plus = torch.tensor(RPROP_ETAS[1], dtype=DTYPE)
        self.one = torch.tensor(1.0, dtype=DTYPE)

    def epoch(self) -> None:
        grad = self.gradient()
        sign = torch.mul(grad, self.prev).sign_()
        factor = torch.where(sign > 0, self.eta_plus, torch.where(sign < 0, self.eta_minus, self.one))
        self.step.mul_(factor).clamp_(*RPROP_STEP_LIMITS)
        grad.masked_fill_(sign < 0, 0.0)  # a flipped gradient counts as 0 (no double shrink)
        self.theta.addcmul_(grad.sign(), self.step, value=-1.0)
        self.prev.copy_(grad)


class _LeanBpEpoch(_FlatNet):
    def __init__(self, net: NetWeights, x: FloatArray, t: FloatArray, config: TrainConfig) -> None:
        super().__init__(net, x, t)
        self.lr, self.momentum = config.lr, config.momentum
        self.velocity: torch.Tensor | None = None
        self.scale = 1.0 / len(x)  # mean gradient, see the module docstring

    def epoch(self) -> None:
        grad = self.gradient().mul_(self.scale)
        if self.velocity is None:  # torch.optim.SGD: the first buffer is the gradient itself
            self.velocity = grad.clone()
        else:
            self.velocity.mul_(self.momentum).add_(grad)
        self.theta.sub_(self.velocity * self.lr)  # not add(alpha=): fused on some CPUs, not on others


class _LeanBpStoch:
    """One update per pattern, in order; numpy on single vectors. Biases ride
    along as the last column of augmented matrices (inputs and hidden
    activations get a constant 1), halving the calls per update."""
    v1: FloatArray | None
    v2: FloatArray | None

    def __init__(self, net: NetWeights, x: FloatArray, t: FloatArray, config: TrainConfig) -> None:
        self.h = net.spec.hidden
        self.w1 = np.concatenate([net.w1, net.b1[:, None]], axis=1)  # (H, n_in + 1)
        self.w2 = np.concatenate([net.w2, net.b2[:, None]], axis=1)  # (n_out, H + 1)
        self.v1 = self.v2 = None  # momentum terms (torch.optim.SGD buffers)
        self.x = np.concatenate([x, np.ones((len(x), 1))], axis=1)
        self.t, self.lr, self.momentum = t, config.lr, config.momentum
        self.ha = np.ones(self.h + 1)

    def epoch(self) -> None:
        """One pass in dataset order; products in core/fixed.py's fixed order (BLAS's gemv
        sums in an order that depends on its CPU kernel)."""
        w1, w2, ha, h_n = self.w1, self.w2, self.ha, self.h
        for xp, tp in zip(self.x, self.t, strict=False):
            h = sigmoid(dot_rows(w1, xp))
            ha[:h_n] = h
            o = sigmoid(dot_rows(w2, ha))
            d2 = (o - tp) * o * (1.0 - o)
            d1 = dot_rows(w2[:, :h_n].T, d2) * h * (1.0 - h)
            self._update(np.multiply.outer(d1, xp), np.multiply.outer(d2, ha))

    def _update(self, g1: FloatArray, g2: FloatArray) -> None:
        if self.v1 is None or self.v2 is None:
            self.v1, self.v2 = g1, g2
        else:
            self.v1 *= self.momentum
            self.v1 += g1
            self.v2 *= self.momentum
            self.v2 += g2
        self.w1 -= self.lr * self.v1
        self.w2 -= self.lr * self.v2

    def weights(self, net: NetWeights) -> NetWeights:
        h = self.h
        return NetWeights(net.spec, self.w1[:, :-1].copy(), self.w1[:, -1].copy(),
                          self.w2[:, :h].copy(), self.w2[:, h].copy(), meta=net.meta)


def _lean_trainer(net: NetWeights, x: FloatArray, t: FloatArray,
                  config: TrainConfig) -> _LeanRprop | _LeanBpEpoch | _LeanBpStoch:
    classes: dict[str, type[_LeanRprop | _LeanBpEpoch | _LeanBpStoch]] = {
        "rprop": _LeanRprop, "bpepoch": _LeanBpEpoch, "bpstoch": _LeanBpStoch}
    cls = classes[config.algo]
    return cls(net, x, t, config)


# ---- the stock torch path: module, autograd, torch.optim ----

class _TorchTrainer:
    def __init__(self, net: NetWeights, x: FloatArray, t: FloatArray, config: TrainConfig) -> None:
        self.model = SigmoidMLP.from_weights(net)
        self.x, self.t, self.algo = torch.from_numpy(x), torch.from_numpy(t), config.algo
        params = self.model.parameters()
        if config.algo == "rprop":
            self.opt: torch.optim.Optimizer = torch.optim.Rprop(params, lr=RPROP_STEP0, etas=RPROP_ETAS,
                                         step_sizes=RPROP_STEP_LIMITS)
        else:
            self.opt = torch.optim.SGD(params, lr=config.lr, momentum=config.momentum)

    def _step(self, x: torch.Tensor, t: torch.Tensor, scale: float) -> None:
        self.opt.zero_grad()
        loss = 0.5 * ((self.model(x) - t) ** 2).sum() * scale
        loss.backward()
        self.opt.step()

    def epoch(self) -> None:
        if self.algo == "bpstoch":
            for i in range(len(self.x)):
                self._step(self.x[i:i + 1], self.t[i:i + 1], 1.0)
        else:
            self._step(self.x, self.t, 1.0 / len(self.x) if self.algo == "bpepoch" else 1.0)

    def weights(self, net: NetWeights) -> NetWeights:
        return self.model.to_weights(net.meta)


