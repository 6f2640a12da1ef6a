"""Closed-loop success: roll the policy out in the simulator on evaluation resets seeded apart from the demos."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import numpy as np
import torch

from crilx.data.seeds import episode_seed
from crilx.models.convert import uint8_to_float
from crilx.sim.rollout import Episode, rollout


@dataclass(frozen=True)
class RolloutJob:
    task: str
    seeds: tuple[int, ...]
    cap: int


def eval_seeds(base: int, task: str, episodes: int) -> tuple[int, ...]:
    return tuple(episode_seed(base, task, "eval", k) for k in range(episodes))


def policy_actor(policy: torch.nn.Module, device: torch.device) -> Callable[[Any, np.ndarray], int]:
    policy.eval()

    @torch.inference_mode()
    def act(env: Any, frame: np.ndarray) -> int:
        x = uint8_to_float(torch.from_numpy(np.ascontiguousarray(frame))[None].to(device))
        return int(policy(x).argmax(1).item())

    return act


def run_policy(env: Any, policy: torch.nn.Module, device: torch.device, job: RolloutJob) -> list[Episode]:
    act = policy_actor(policy, device)
    return [rollout(env, act, s, job.cap) for s in job.seeds]


def run_expert_job(env: Any, expert: Any, job: RolloutJob) -> list[Episode]:
    return [rollout(env, expert.act, s, job.cap, on_reset=expert.reset) for s in job.seeds]


def save_gif(path: Path, frames: np.ndarray, scale: int = 3, fps: int = 8) -> Path:
    """Upscaled animation of an episode, written atomically."""
    import io

    import imageio.v2 as imageio

    from crilx.io import atomic_write_bytes

    big = np.repeat(np.repeat(np.asarray(frames), scale, axis=1), scale, axis=2)
    buf = io.BytesIO()
    imageio.mimsave(buf, list(big), format="GIF", duration=1000 / fps, loop=0)
    return atomic_write_bytes(path, buf.getvalue())
