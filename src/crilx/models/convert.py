"""The one place where frames change representation: uint8 HWC arrays for storage, float CHW in [-1, 1] for networks.

Training loops keep their data as a uint8 tensor on the device (a quarter of the
float size) and convert each batch there, so that feeding never leaves the device.
"""

from __future__ import annotations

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
