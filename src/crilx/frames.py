"""The one place where frames change representation: uint8 HWC arrays for storage, float CHW in [-1, 1] for networks.

Training loops keep their data as a uint8 tensor on the device (a quarter of the
float size) and convert each batch there, so that feeding never leaves the device.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import torch


def frames_to_device(frames: np.ndarray, device: torch.device | str) -> torch.Tensor:
    """Move stored frames to the device unchanged: (N, 64, 64, 3) uint8 -> (N, 64, 64, 3) uint8 tensor."""
    frames = np.ascontiguousarray(frames)
    if frames.dtype != np.uint8 or frames.ndim != 4 or frames.shape[-1] != 3:
        raise ValueError(f"frames must be uint8 (N, H, W, 3), got {frames.dtype} {frames.shape}")
    return torch.from_numpy(frames).to(device)


def uint8_to_float(frames: torch.Tensor) -> torch.Tensor:
    """(B, H, W, 3) uint8 tensor -> (B, 3, H, W) float32 in [-1, 1], on the same device."""
    return frames.permute(0, 3, 1, 2).float().div_(127.5).sub_(1.0)


def float_to_uint8(images: torch.Tensor) -> torch.Tensor:
    """(B, 3, H, W) float in [-1, 1] -> (B, H, W, 3) uint8 tensor, rounded and clipped, on the same device."""
    return images.detach().add(1.0).mul_(127.5).round_().clamp_(0, 255).to(torch.uint8).permute(0, 2, 3, 1)


def to_tensor(frames: np.ndarray, device: torch.device | str) -> torch.Tensor:
    """(N, 64, 64, 3) uint8 array -> (N, 3, 64, 64) float32 tensor in [-1, 1] on `device`."""
    return uint8_to_float(frames_to_device(frames, device))


def to_numpy(images: torch.Tensor) -> np.ndarray:
    """(N, 3, 64, 64) float tensor in [-1, 1] (any device) -> (N, 64, 64, 3) uint8 array."""
    return np.ascontiguousarray(float_to_uint8(images).cpu().numpy())


def frames_with_tasks(
    frames: np.ndarray, task_ids: np.ndarray, device: torch.device | str
) -> tuple[torch.Tensor, torch.Tensor]:
    """A frame model's training set on the device: (N, 64, 64, 3) uint8 frames and (N,) long task ids."""
    data = frames_to_device(frames, device)
    tasks = torch.as_tensor(np.asarray(task_ids), dtype=torch.long, device=device)
    if len(data) != len(tasks) or not len(data):
        raise ValueError("need as many task ids as frames, and at least one frame")
    return data, tasks


def render_in_batches(
    n: int,
    task_id: int,
    num_tasks: int,
    batch: int,
    device: torch.device,
    render: Callable[[torch.Tensor], torch.Tensor],
) -> np.ndarray:
    """(n, 64, 64, 3) uint8 frames of task `task_id`, `render(task)` called on (b,) task tensors of at most `batch`."""
    if not 0 <= task_id < num_tasks:
        raise ValueError(f"task_id {task_id} outside 0..{num_tasks - 1}")
    out = []
    with torch.inference_mode():
        for i in range(0, n, batch):
            task = torch.full((min(batch, n - i),), task_id, dtype=torch.long, device=device)
            out.append(to_numpy(render(task)))
    return np.concatenate(out) if out else np.zeros((0, 64, 64, 3), np.uint8)
