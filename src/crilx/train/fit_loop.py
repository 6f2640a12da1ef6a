"""One step runner for every trainable part: the loop around a model's training step, written once.

Why: the frame generators, the next-frame predictor, MoCoGAN and the policy trainer each
had their own copy of the same loop (divergence-guard snapshot, timer, progress bar, guard
check, optimiser step, periodic logging, summary), and the copies drifted: MoCoGAN built a
new guard on every fit, so its rollback state and recovery count restarted where the others
carried on. With `FitLoop` a model supplies only its networks and a `step`; what happens
around the step -- and so how a rollback, a log record or a summary looks -- is the same
for every part.

Use:
    self.guard = DivergenceGuard("vae", [net], [opt])
    self.loop = FitLoop(self.guard, log_every=50)
    ...
    def _train_step(self, step: int) -> dict[str, torch.Tensor] | None:
        loss = ...
        if not self.loop.update(loss, self.opt):   # guard check, then backward and optimiser step
            return None                              # rolled back: nothing to record
        return {"loss": loss.detach()}
    summary = self.loop.run(self._train_step, steps, batch_size, progress=progress, log=log)

The step's contract: it draws its batch, computes its losses and passes each to `update`
with the optimiser that loss drives (a GAN step calls it twice). It returns the numbers
to record (detached tensors or floats), or None when there is nothing to record.

What the guard counts as progress (its `step_done`, which paces the snapshots) is fixed
per model by `count`:
  "step"    (default) a step in which no `update` was rolled back. A step with a rollback
            is not done: no `step_done`, no `on_step`, no log record (what it returned
            before the rollback is still recorded).
  "update"  each good update on its own: the step calls `done()` once an update and what
            belongs to it (e.g. an EMA of the weights) is complete, and a rollback in one
            update does not void the step's others, so every step is recorded and logged.
            MoCoGAN's snapshots have always been paced this way.
"""

from __future__ import annotations

import time
from collections import defaultdict
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
import torch

from crilx.train.guard import DivergenceGuard
from crilx.train.progress import progress_bar

Metrics = Mapping[str, torch.Tensor | float]
StepFn = Callable[[int], Metrics | None]
LogFn = Callable[[dict], None]


@dataclass(eq=False)
class FitLoop:
    """Runs a model's `step` under its divergence guard, with a timer, a progress bar, periodic logs and a summary.

    One per model, kept for the model's life, so that the guard's rollback state carries
    across fits. Options, fixed per model:
      log_every          steps between calls of `run`'s `log` (and updates of the bar's postfix)
      reduce             "last": the summary and log records carry each loss's latest value (kept
                         as tensors between logs, so no device sync per step); "mean": means over
                         the fit (summary) and over the steps since the last record (log)
      rate_key           name of the summary's throughput figure (steps * samples_per_step / seconds)
      count              what the guard counts as progress, "step" or "update" (module docstring)
      snapshot_at_start  snapshot the guard when a fit starts (False keeps the periodic snapshots
                         of earlier fits as the rollback point)
      desc               the progress bar's label
    """

    guard: DivergenceGuard
    log_every: int = 50
    reduce: Literal["last", "mean"] = "last"
    rate_key: str = "samples_per_s"
    count: Literal["step", "update"] = "step"
    snapshot_at_start: bool = True
    desc: str | None = None
    _step: int = field(default=0, init=False, repr=False)  # the step being run
    _rolled_back: bool = field(default=False, init=False, repr=False)  # did an update of this step roll back

    def __post_init__(self) -> None:
        if self.log_every < 1 or self.reduce not in ("last", "mean") or self.count not in ("step", "update"):
            raise ValueError("need log_every >= 1, reduce 'last' or 'mean' and count 'step' or 'update'")
        self.desc = self.desc or self.guard.name

    def update(self, loss: torch.Tensor, optimizer: torch.optim.Optimizer, step: int | None = None) -> bool:
        """Ask the guard about `loss`; if finite, backward it and step `optimizer` (True), else it rolled back (False).

        `step` (default: the step being run) is the index the guard reports a rollback at.
        """
        if not self.guard.check(loss, self._step if step is None else step):
            self._rolled_back = True
            return False
        optimizer.zero_grad(set_to_none=True)
        loss.backward()
        optimizer.step()
        return True

    def done(self, step: int | None = None) -> None:
        """With count="update": one good update is complete; the guard counts it (and snapshots when due)."""
        self.guard.step_done(self._step if step is None else step)

    def run(
        self, step: StepFn, steps: int, samples_per_step: int,  # what to run, how long, for the throughput
        progress: bool = False, log: LogFn | None = None, on_step: Callable[[int, Metrics], None] | None = None,
        finish: Callable[[], None] | None = None, first_step: int = 0, desc: str | None = None,
    ) -> dict[str, float]:
        """Call `step(i)` for i in first_step .. first_step + steps - 1 and return the summary.

        `on_step(i, metrics)` runs after every step the guard counted as done (after its `step_done`;
        with count="update", after every step); `log({"step": i + 1, **losses})` likewise, on every
        `log_every`-th step of this fit; `finish()`
        once after the last step, inside the timing (e.g. re-estimating batch-norm statistics).
        The summary: the losses (see `reduce`), `steps`, `updates` (steps without a rollback) and
        `samples` (updates x samples_per_step: what was really spent), `seconds`, the throughput under
        `rate_key`, and `recoveries` (the guard's rollbacks so far, over all fits).
        """
        if self.snapshot_at_start:
            self.guard.snapshot()
        record = _Means() if self.reduce == "mean" else _Last()
        good = 0  # steps with no rollback: the updates this fit really made
        start = time.perf_counter()
        bar = progress_bar(range(steps), desc or self.desc, progress)
        for i in bar:
            self._step, self._rolled_back = first_step + i, False
            metrics = step(self._step)
            if metrics:
                record.add(metrics)
            good += not self._rolled_back
            if self.count == "step":
                if self._rolled_back:
                    continue
                self.guard.step_done(self._step)
            if on_step is not None:
                on_step(self._step, metrics or {})
            if (i + 1) % self.log_every == 0 and (log is not None or progress):
                values = record.window()
                bar.set_postfix(**{k: f"{v:.4g}" for k, v in values.items()})
                if log is not None:
                    log({"step": self._step + 1, **values})
        if finish is not None:
            finish()
        seconds = time.perf_counter() - start
        return {
            **record.summary(),
            "steps": steps,
            "updates": good,
            "samples": good * samples_per_step,
            "seconds": seconds,
            self.rate_key: steps * samples_per_step / max(seconds, 1e-9),
            "recoveries": len(self.guard.recoveries),
        }


class _Last:
    """Each loss's latest value, as given (tensors stay on the device until a record is made)."""

    def __init__(self) -> None:
        self.last: dict[str, torch.Tensor | float] = {}

    def add(self, metrics: Metrics) -> None:
        self.last.update(metrics)

    def window(self) -> dict[str, float]:
        return {k: float(v) for k, v in self.last.items()}

    summary = window


class _Means:
    """Every value as a float: means over the fit, and over the steps since the last record."""

    def __init__(self) -> None:
        self.total: dict[str, list[float]] = defaultdict(list)
        self.recent: dict[str, list[float]] = defaultdict(list)

    def add(self, metrics: Metrics) -> None:
        for k, v in metrics.items():
            value = float(v)
            self.total[k].append(value)
            self.recent[k].append(value)

    def window(self) -> dict[str, float]:
        out = _means(self.recent)
        self.recent.clear()
        return out

    def summary(self) -> dict[str, float]:
        return _means(self.total)


def _means(values: dict[str, list[float]]) -> dict[str, float]:
    return {k: float(np.mean(v)) for k, v in values.items() if v}
