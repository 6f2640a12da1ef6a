"""Pieces the generative strategies share: building their models from config, and labelling by the policy."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import torch
from omegaconf import DictConfig, OmegaConf

from crilx.models.convert import to_tensor
from crilx.models.registry import GENERATORS, PREDICTORS
from crilx.sim.actions import NUM_ACTIONS

FIT_KEYS = ("name", "steps", "batch_size")


@dataclass(frozen=True)
class FitBudget:
    steps: int
    batch_size: int

    def spent(self, summary: dict) -> dict[str, float]:
        """What one fit consumed: updates (critic steps for a GAN), real samples scored, wall seconds."""
        return {"updates": self.steps, "samples": self.steps * self.batch_size,
                "seconds": float(summary.get("seconds", 0.0))}


def build_model(registry, node: DictConfig | None, group: str, **kwargs: Any) -> tuple[Any, FitBudget]:
    """A component from its config node: `name` picks it, `steps`/`batch_size` are its training budget."""
    if node is None:
        raise ValueError(f"this replay strategy needs a {group}; choose one with {group}=NAME")
    params = {k: v for k, v in OmegaConf.to_container(node, resolve=True).items() if k not in FIT_KEYS}
    return registry.build(node.name, **kwargs, **params), FitBudget(int(node.steps), int(node.batch_size))


def build_generator(cfg: DictConfig, num_tasks: int, device: torch.device, seed: int):
    return build_model(GENERATORS, cfg.get("generator"), "generator", num_tasks=num_tasks, device=device, seed=seed)


def build_predictor(cfg: DictConfig, num_tasks: int, device: torch.device, seed: int):
    return build_model(
        PREDICTORS, cfg.get("predictor"), "predictor", num_tasks=num_tasks, num_actions=NUM_ACTIONS,
        device=device, seed=seed,
    )


@torch.inference_mode()
def label_frames(policy: torch.nn.Module, frames: np.ndarray, device: torch.device, batch: int = 512) -> np.ndarray:
    """(N, 64, 64, 3) uint8 -> (N,) the policy's greedy actions: how the previous policy labels replayed states."""
    was = policy.training
    policy.eval()
    out = [policy(to_tensor(frames[s : s + batch], device)).argmax(1).cpu() for s in range(0, len(frames), batch)]
    policy.train(was)
    return torch.cat(out).numpy().astype(np.int64) if out else np.zeros(0, np.int64)


