"""Behaviour cloning of the policy on a mix of real and replayed trajectories, tasks equally weighted."""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np
import torch
import torch.nn.functional as F

from crilx.frames import frames_to_device, uint8_to_float
from crilx.train.augment import AugmentConfig, augment
from crilx.train.fit_loop import FitLoop
from crilx.train.guard import DivergenceGuard
from crilx.train.lr_schedule import schedule
from crilx.train.state import Checkpointed
from crilx.train.weight_average import WeightAverage
from crilx.trajectories import Trajectories


@dataclass
class BalancedSampler:
    """Draws frame indices so that every task present is equally likely (lambda_i = 1/t), on the device.

    A task first, uniformly, then a frame of that task uniformly: no per-sample
    Python, and the mix stays balanced however many frames each task has. `shares` (task -> weight) replaces the
    uniform choice of task where a stage's rule says so (an offline stage's `train.offline_mix`).
    """

    frame_task: torch.Tensor  # (N,) task of each frame
    generator: torch.Generator
    shares: Mapping[int, float] | None = None
    order: torch.Tensor = field(init=False)
    starts: torch.Tensor = field(init=False)
    counts: torch.Tensor = field(init=False)
    weights: torch.Tensor | None = field(init=False)

    def __post_init__(self) -> None:
        self.order = torch.argsort(self.frame_task, stable=True)
        tasks, counts = torch.unique_consecutive(self.frame_task[self.order], return_counts=True)
        self.counts = counts
        self.starts = torch.cumsum(counts, 0) - counts
        self.weights = None
        if self.shares is not None:
            present = [int(t) for t in tasks]
            if set(present) != {int(t) for t in self.shares}:
                raise ValueError(f"task shares for tasks {sorted(self.shares)}, but the data holds tasks {present}")
            self.weights = torch.tensor([float(self.shares[t]) for t in present], dtype=torch.float64,
                                        device=self.frame_task.device)

    def sample(self, n: int) -> torch.Tensor:
        dev = self.frame_task.device
        if self.weights is None:
            t = torch.randint(len(self.counts), (n,), generator=self.generator, device=dev)
        else:
            t = torch.multinomial(self.weights, n, replacement=True, generator=self.generator)
        u = torch.rand(n, generator=self.generator, device=dev)
        offset = (u * self.counts[t]).long().clamp_max(self.counts[t] - 1)
        return self.order[self.starts[t] + offset]


def native_bf16(device: torch.device | str = "cpu") -> bool:
    """Whether bf16 runs natively here (CPU: AMX or AVX-512 BF16; CUDA: the card says): elsewhere autocast
    emulates it, slower than fp32, so `bf16=True` only pays where this is true."""
    device = torch.device(device)
    if device.type == "cuda":
        return torch.cuda.is_available() and torch.cuda.is_bf16_supported()
    try:
        cpuinfo = Path("/proc/cpuinfo").read_text()
    except OSError:
        return False
    flags = next((line.split(":", 1)[1].split() for line in cpuinfo.splitlines() if line.startswith("flags")), [])
    return bool({"amx_bf16", "avx512_bf16"} & set(flags))


@dataclass
class _Fit:
    """What one fit's updates read, made when it starts and dropped when it ends, so that nothing of a fit
    outlives it on the trainer (a checkpoint between fits holds the trainer alone)."""

    frames: torch.Tensor  # (N, 64, 64, 3) uint8 on the device
    actions: torch.Tensor  # (N,) class indices, or (N, A) label distributions (the same loss against soft targets)
    sampler: BalancedSampler
    batch_size: int
    steps: int  # the fit's updates, which the schedule spans
    base_lr: list[float]  # the optimiser's rates when the fit began (a resumed run's, rollbacks in)
    base_scale: float  # the guard's rate scale then
    average: WeightAverage | None  # the weights' moving average the fit ends on (train.weight_average)


class PolicyTrainer(Checkpointed):
    """Owns the policy's optimiser and random stream, so that a resumed run continues exactly.

    `channels_last` keeps the policy and each batch in NHWC (what oneDNN and cuDNN convs prefer);
    `bf16` runs forward and loss under bf16 autocast (backward outside it, weights and Adam in fp32).
    `weight_average` d > 0 keeps an exponential moving average of the weights through each fit (each update
    moves it 1 - d of the way to the new weights) and ends the fit with the policy set to it: at a small
    budget the last weights sit at a random point of a noisy path, and a closed-loop policy pays for every
    wrong switch of axis on it (experiments/ceiling). The next fit starts from the averaged weights.
    `lr_schedule` names how the learning rate moves through each fit (`crilx.train.lr_schedule`).
    All off (and the constant schedule) is the trainer as it always was, bit for bit.
    """

    def __init__(
        self, policy: torch.nn.Module, lr: float, augment_cfg: AugmentConfig, device: torch.device, seed: int,
        channels_last: bool = False, bf16: bool = False, weight_average: float = 0.0, lr_schedule: str = "constant",
    ) -> None:
        if not 0.0 <= weight_average < 1.0:
            raise ValueError(f"weight_average must lie in [0, 1), got {weight_average}")
        self.policy = policy.to(device)
        if channels_last:
            self.policy.to(memory_format=torch.channels_last)  # in place: the optimiser below sees the same tensors
        self.device = device
        self.channels_last = channels_last
        self.bf16 = bf16
        self.weight_average = weight_average
        self.optimizer = torch.optim.Adam(policy.parameters(), lr=lr)
        self.schedule = schedule(lr_schedule)  # an unknown name fails here, not at the first update
        self.augment_cfg = augment_cfg
        self.generator = torch.Generator(device=device).manual_seed(seed)
        self.guard = DivergenceGuard("policy", [policy], [self.optimizer])
        # no snapshot when a fit starts: the rollback point stays the last periodic snapshot, as it always was
        self.loop = FitLoop(self.guard, log_every=20, snapshot_at_start=False)

    def fit(
        self,
        data: Trajectories,
        steps: int,
        batch_size: int,
        on_step: Callable[[int, float], None] | None = None,
        progress: bool = False,
        desc: str = "policy",
        task_shares: Mapping[int, float] | None = None,
    ) -> dict[str, Any]:
        """Train `steps` batches; `on_step(step, loss)` runs after each (curve points, logging); `task_shares`:
        each task's share of the batches (None: equal).

        The summary: `final_loss` (mean of the last 20 losses; None if no step succeeded),
        `loss` (the last), `steps`, `seconds`, `samples_per_s` and `recoveries`.
        """
        frames = frames_to_device(np.asarray(data.frames), self.device)
        # class indices, or (N, A) distributions where the data carries soft labels: the same cross-entropy
        labels = np.asarray(data.actions) if data.targets is None else np.asarray(data.targets, np.float32)
        actions = torch.from_numpy(labels).to(self.device)
        sampler = BalancedSampler(torch.from_numpy(data.frame_task()).to(self.device), self.generator, task_shares)
        self.policy.train()
        losses: list[float] = []

        def done(step: int, metrics: Mapping[str, Any]) -> None:
            losses.append(float(metrics["loss"]))
            if on_step is not None:
                on_step(step, losses[-1])

        run = _Fit(frames, actions, sampler, batch_size, steps, [g["lr"] for g in self.optimizer.param_groups],
                   self.guard.lr_scale, WeightAverage(self.policy, self.weight_average) if self.weight_average else None)
        finish = run.average.apply if run.average is not None else None
        summary = self.loop.run(partial(self._train_step, run), steps, batch_size, progress=progress, on_step=done,
                                desc=desc, finish=finish)
        self._set_lr(run, 1.0)  # between fits the optimiser holds the unscheduled rate, as a checkpoint stores it
        return {"final_loss": float(np.mean(losses[-20:])) if losses else None, **summary}

    def _train_step(self, run: _Fit, step: int) -> dict[str, torch.Tensor] | None:
        """One cross-entropy update on an augmented, task-balanced batch; None when the guard rolled back."""
        self._set_lr(run, self.schedule(step, run.steps))
        idx = run.sampler.sample(run.batch_size)
        x = augment(uint8_to_float(run.frames[idx]), self.augment_cfg, self.generator)
        loss = self._loss(x, run.actions[idx])
        if not self.loop.update(loss, self.optimizer):
            return None
        if run.average is not None:
            run.average.update()
        return {"loss": loss.detach()}

    def _set_lr(self, run: _Fit, factor: float) -> None:
        """The fit's starting rate times the schedule's factor, and halved for good by every rollback in the fit."""
        rollbacks = self.guard.lr_scale / run.base_scale
        for group, base in zip(self.optimizer.param_groups, run.base_lr, strict=True):
            group["lr"] = base * factor * rollbacks

    def _loss(self, x: torch.Tensor, actions: torch.Tensor) -> torch.Tensor:
        """Cross-entropy of the policy on x in the trainer's memory format and precision (the bench times this too)."""
        if self.channels_last:
            x = x.contiguous(memory_format=torch.channels_last)
        autocast = (torch.autocast(device_type=torch.device(self.device).type, dtype=torch.bfloat16) if self.bf16
                    else contextlib.nullcontext())
        with autocast:
            return F.cross_entropy(self.policy(x), actions)

    def _parts(self) -> dict[str, Any]:
        return {"policy": self.policy, "optimizer": self.optimizer, "generator": self.generator}
