"""Pieces the generative strategies share: building their models from config, and labelling by the policy."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import torch
from omegaconf import DictConfig, OmegaConf

from crilx.frames import to_tensor
from crilx.models.registry import Role

FIT_KEYS = ("name", "steps", "batch_size")

# How a stage's generator or predictor steps follow from the configured figure and the number of tasks the
# models must hold after the stage. "stage": the same every stage, the paper's; then each earlier task's share
# of the fit shrinks as tasks are added (over ten tasks the first-frame generator no longer draws the tasks
# whose frames differ in a few pixels, experiments/ten/probes). "task": the figure per task held, so every task
# keeps its share; the total grows with the square of the sequence's length.
STEP_RULES: dict[str, Callable[[int, int], int]] = {
    "stage": lambda steps, held: steps,
    "task": lambda steps, held: steps * max(1, held),
}


@dataclass(frozen=True)
class FitBudget:
    steps: int
    batch_size: int
    rule: str = "stage"  # a key of STEP_RULES

    def steps_for(self, held: int) -> int:
        """The steps of a fit after which the model must hold `held` tasks."""
        return STEP_RULES[self.rule](self.steps, held)

    def spent(self, summary: dict, reused: bool = False, seconds: float | None = None) -> dict[str, float]:
        """What one fit consumed, from its summary: updates made (rolled-back ones excluded; critic updates for a
        GAN, and then its generator's own `generator_updates`), real frames scored in them, wall seconds (this
        run's: `seconds` where the fit was loaded from the fit cache, `reused`, with the seconds it took when it
        was made as `made_seconds`)."""
        own = {"generator_updates": int(summary["generator_updates"])} if "generator_updates" in summary else {}
        made = float(summary.get("seconds", 0.0))
        cached = {"reused": 1, "made_seconds": made} if reused else {"reused": 0}
        return {"updates": int(summary["updates"]), "samples": int(summary["samples"]),
                "seconds": made if seconds is None or not reused else float(seconds), **own, **cached}


def fit_once(ctx: Any, part: Any, budget: FitBudget, name: str, data: tuple,
             fit: Callable[[int, int], dict]) -> dict[str, float]:
    """`fit(steps, batch_size)` of a replay model at the stage's budget, through the run's fit cache (loaded where
    the same part was fitted on the same data before: `crilx.train.fit_cache`); what it spent."""
    steps = budget.steps_for(ctx.held)
    t0 = time.perf_counter()
    summary, reused = ctx.fits.once(part, (data, steps, budget.batch_size),
                                    lambda: fit(steps, budget.batch_size), name)
    return budget.spent(summary, reused, time.perf_counter() - t0)


def build_part(
    cfg: DictConfig, role: Role, num_tasks: int, device: torch.device, seed: int, **extra: Any
) -> tuple[Any, FitBudget]:
    """The model of `role` that its config group names: `name` picks it, `steps`/`batch_size` are its budget.

    `crilx.validate` has checked that the name fills this role (a strategy's `needs`); `extra` are
    arguments the strategy supplies (a predictor's `num_actions`).
    """
    node = cfg.get(role.group)
    if node is None:
        raise ValueError(f"this replay strategy needs a {role.title}; choose one with {role.group}=NAME")
    params = {k: v for k, v in OmegaConf.to_container(node, resolve=True).items() if k not in FIT_KEYS}
    model = role.registry.build(node.name, num_tasks=num_tasks, device=device, seed=seed, **extra, **params)
    return model, FitBudget(int(node.steps), int(node.batch_size), str(cfg.budget.replay_steps_per))


@torch.inference_mode()
def _policy_logits(policy: torch.nn.Module, frames: np.ndarray, device: torch.device, batch: int) -> torch.Tensor:
    """(N, 64, 64, 3) uint8 -> (N, A) the policy's logits in eval mode, in batches; its mode is restored after."""
    was = policy.training
    policy.eval()
    out = [policy(to_tensor(frames[s : s + batch], device)).cpu() for s in range(0, len(frames), batch)]
    policy.train(was)
    return torch.cat(out) if out else torch.zeros((0, 0))


def label_frames(policy: torch.nn.Module, frames: np.ndarray, device: torch.device, batch: int = 512) -> np.ndarray:
    """(N, 64, 64, 3) uint8 -> (N,) the policy's greedy actions: how the previous policy labels replayed states."""
    return _policy_logits(policy, frames, device, batch).argmax(1).numpy().astype(np.int64)


def labelled(policy: torch.nn.Module, frames: np.ndarray, device: torch.device, soft: bool,
             batch: int = 512) -> tuple[np.ndarray, np.ndarray | None]:
    """(the policy's greedy actions (N,), and with `soft` its action distributions (N, A) float32, else None): the
    labels a replayed state carries (`replay.soft_labels`); the distribution's argmax is the action."""
    logits = _policy_logits(policy, frames, device, batch)
    actions = logits.argmax(1).numpy().astype(np.int64)
    return actions, (logits.softmax(1).float().numpy() if soft else None)
