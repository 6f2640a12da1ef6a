"""Behaviour cloning of the policy on a mix of real and replayed trajectories, tasks equally weighted."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import torch
import torch.nn.functional as F
from tqdm.auto import tqdm

from crilx.models.augment import AugmentConfig, augment
from crilx.models.convert import frames_to_device, uint8_to_float
from crilx.train.guard import DivergenceGuard
from crilx.trajectories import Trajectories


@dataclass
class BalancedSampler:
    """Draws frame indices so that every task present is equally likely (lambda_i = 1/t), on the device.

    A task first, uniformly, then a frame of that task uniformly: no per-sample
    Python, and the mix stays balanced however many frames each task has.
    """

    frame_task: torch.Tensor  # (N,) task of each frame
    generator: torch.Generator
    order: torch.Tensor = field(init=False)
    starts: torch.Tensor = field(init=False)
    counts: torch.Tensor = field(init=False)

    def __post_init__(self) -> None:
        self.order = torch.argsort(self.frame_task, stable=True)
        _, counts = torch.unique_consecutive(self.frame_task[self.order], return_counts=True)
        self.counts = counts
        self.starts = torch.cumsum(counts, 0) - counts

    def sample(self, n: int) -> torch.Tensor:
        dev = self.frame_task.device
        t = torch.randint(len(self.counts), (n,), generator=self.generator, device=dev)
        u = torch.rand(n, generator=self.generator, device=dev)
        offset = (u * self.counts[t]).long().clamp_max(self.counts[t] - 1)
        return self.order[self.starts[t] + offset]


class PolicyTrainer:
    """Owns the policy's optimiser and random stream, so that a resumed run continues exactly."""

    def __init__(
        self, policy: torch.nn.Module, lr: float, augment_cfg: AugmentConfig, device: torch.device, seed: int
    ) -> None:
        self.policy = policy.to(device)
        self.device = device
        self.optimizer = torch.optim.Adam(policy.parameters(), lr=lr)
        self.augment_cfg = augment_cfg
        self.generator = torch.Generator(device=device).manual_seed(seed)
        self.guard = DivergenceGuard("policy", [policy], [self.optimizer])

    def fit(
        self,
        data: Trajectories,
        steps: int,
        batch_size: int,
        on_step: Callable[[int, float], None] | None = None,
        progress: bool = False,
        desc: str = "policy",
    ) -> dict[str, Any]:
        """Train `steps` batches; `on_step(step, loss)` runs after each (curve points, logging)."""
        frames = frames_to_device(np.asarray(data.frames), self.device)
        actions = torch.from_numpy(np.asarray(data.actions)).to(self.device)
        sampler = BalancedSampler(torch.from_numpy(data.frame_task()).to(self.device), self.generator)
        self.policy.train()
        start, losses = time.perf_counter(), []
        bar = tqdm(range(steps), desc=desc, disable=not progress, leave=False)
        for step in bar:
            idx = sampler.sample(batch_size)
            x = augment(uint8_to_float(frames[idx]), self.augment_cfg, self.generator)
            loss = F.cross_entropy(self.policy(x), actions[idx])
            if not self.guard.check(loss, step):
                continue
            self.optimizer.zero_grad(set_to_none=True)
            loss.backward()
            self.optimizer.step()
            self.guard.step_done(step)
            value = float(loss.detach())
            losses.append(value)
            if progress and step % 20 == 0:
                bar.set_postfix(loss=f"{value:.3f}")
            if on_step is not None:
                on_step(step, value)
        return {"final_loss": float(np.mean(losses[-20:])) if losses else None, "seconds": time.perf_counter() - start}

    def state_dict(self) -> dict[str, Any]:
        return {
            "policy": self.policy.state_dict(),
            "optimizer": self.optimizer.state_dict(),
            "generator": self.generator.get_state(),
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.policy.load_state_dict(state["policy"])
        self.optimizer.load_state_dict(state["optimizer"])
        self.generator.set_state(state["generator"])
        self.guard.snapshot()
