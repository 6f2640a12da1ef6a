"""Held-out action accuracy: does the policy pick the expert's action on demonstrations it never trained on."""

from __future__ import annotations

import numpy as np
import torch

from crilx.frames import uint8_to_float
from crilx.trajectories import Trajectories


@torch.inference_mode()
def action_accuracy(policy: torch.nn.Module, data: Trajectories, device: torch.device, batch: int = 512) -> float:
    """Share of frames whose greedy action equals the demonstrated one."""
    if data.num_frames == 0:
        raise ValueError("no held-out frames to evaluate on")
    was_training = policy.training
    policy.eval()
    correct = 0
    for s in range(0, data.num_frames, batch):
        x = uint8_to_float(torch.from_numpy(np.array(data.frames[s : s + batch])).to(device))
        target = torch.from_numpy(np.array(data.actions[s : s + batch]))
        correct += int((policy(x).argmax(1).cpu() == target).sum())
    policy.train(was_training)
    return correct / data.num_frames
