"""Divergence guard shared by every training loop.

GAN training in particular can blow up to NaN/inf without warning, hours into a
sweep. The loop asks the guard about each loss before stepping; the guard keeps
a copy of the last good weights and optimiser states and rolls back to it.

Recovery rule: on a non-finite loss (or non-finite weights found when taking a
snapshot) the guard restores every module and optimiser to the last snapshot,
multiplies every learning rate by `lr_factor` (0.5), and tells the loop to skip
the step. Snapshots are taken every `snapshot_every` good steps, so a snapshot
after a recovery means training got that far again, and the retry count starts
over; a lowered learning rate stays lowered. More than `max_retries` recoveries
without reaching a new snapshot raise `DivergenceError`.

Use:
    guard = DivergenceGuard("wgangp", [gen, critic], [opt_g, opt_d])
    for step in range(steps):
        loss = ...
        if not guard.check(loss, step):
            continue              # rolled back; skip backward and optimiser step
        loss.backward(); opt.step()
        guard.step_done(step)     # snapshots every K good steps
"""

from __future__ import annotations

import copy
import logging
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import torch
from torch import nn

log = logging.getLogger(__name__)

LossLike = torch.Tensor | float | Sequence[torch.Tensor | float]


class DivergenceError(RuntimeError):
    """Training kept producing non-finite values after every allowed rollback."""


@dataclass(frozen=True)
class Recovery:
    """One rollback: where it happened and the learning-rate scale after it."""

    step: int
    retry: int
    lr_scale: float
    reason: str


class DivergenceGuard:
    """Watches losses of one model's training; generic over any modules and optimisers."""

    def __init__(
        self,
        name: str,
        modules: Iterable[nn.Module],
        optimizers: Iterable[torch.optim.Optimizer],
        snapshot_every: int = 100,
        max_retries: int = 3,
        lr_factor: float = 0.5,
    ) -> None:
        if snapshot_every < 1 or max_retries < 0 or not 0.0 < lr_factor <= 1.0:
            raise ValueError("need snapshot_every >= 1, max_retries >= 0 and 0 < lr_factor <= 1")
        self.name = name
        self.modules = list(modules)
        self.optimizers = list(optimizers)
        self.snapshot_every = snapshot_every
        self.max_retries = max_retries
        self.lr_factor = lr_factor
        self.retries = 0
        self.lr_scale = 1.0
        self.recoveries: list[Recovery] = []
        self._good_since_snapshot = 0
        self._saved: tuple[list[dict], list[dict]] | None = None
        self.snapshot()

    # -- the two calls a training loop makes -----------------------------------
    def check(self, loss: LossLike, step: int) -> bool:
        """True when every loss is finite (go on); otherwise roll back, lower the lr and return False (skip)."""
        if all(_finite(x) for x in _as_list(loss)):
            return True
        self._recover(step, "non-finite loss")
        return False

    def step_done(self, step: int) -> None:
        """Count a good optimiser step; every `snapshot_every` of them, snapshot (or roll back if weights went bad)."""
        self._good_since_snapshot += 1
        if self._good_since_snapshot >= self.snapshot_every:
            if self._weights_finite():
                self.snapshot()
                self.retries = 0
            else:
                self._recover(step, "non-finite weights")

    # -- state -----------------------------------------------------------------
    def snapshot(self) -> None:
        """Keep a copy (on the modules' own devices) of every module and optimiser state."""
        mods = [{k: v.detach().clone() for k, v in m.state_dict().items()} for m in self.modules]
        opts = [copy.deepcopy(o.state_dict()) for o in self.optimizers]
        self._saved = (mods, opts)
        self._good_since_snapshot = 0

    def _recover(self, step: int, reason: str) -> None:
        self.retries += 1
        if self.retries > self.max_retries:
            raise DivergenceError(
                f"{self.name}: {reason} at step {step} persisted after {self.max_retries} rollbacks "
                f"(learning rate already scaled by {self.lr_scale:g}); giving up"
            )
        lrs = [[g["lr"] for g in o.param_groups] for o in self.optimizers]
        assert self._saved is not None
        mods, opts = self._saved
        for m, s in zip(self.modules, mods, strict=False):
            m.load_state_dict(s)
        for o, s, lr in zip(self.optimizers, opts, lrs, strict=False):
            o.load_state_dict(copy.deepcopy(s))
            for g, old in zip(o.param_groups, lr, strict=False):
                g["lr"] = old * self.lr_factor
        self.lr_scale *= self.lr_factor
        self._good_since_snapshot = 0
        rec = Recovery(step, self.retries, self.lr_scale, reason)
        self.recoveries.append(rec)
        log.warning(
            "%s: %s at step %d; restored last good weights, learning rate x%g (retry %d/%d)",
            self.name,
            reason,
            step,
            self.lr_scale,
            self.retries,
            self.max_retries,
        )

    def _weights_finite(self) -> bool:
        return all(bool(torch.isfinite(p).all()) for m in self.modules for p in m.parameters())


def _as_list(loss: LossLike) -> list[torch.Tensor | float]:
    return list(loss) if isinstance(loss, (list, tuple)) else [loss]


def _finite(x: torch.Tensor | float) -> bool:
    if isinstance(x, torch.Tensor):
        return bool(torch.isfinite(x.detach()).all())
    return bool(torch.isfinite(torch.tensor(float(x))))
