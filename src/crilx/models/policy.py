"""The paper's policy: a CNN from a 64x64 RGB frame to logits over the 7 discrete actions."""

from __future__ import annotations

from collections.abc import Sequence

import torch
from torch import nn

from crilx.registry import Registry
from crilx.sim.actions import NUM_ACTIONS

POLICIES: Registry[nn.Module] = Registry("policy")


@POLICIES.register("cnn")
class CNNPolicy(nn.Module):
    """frames (B, 3, 64, 64) float in [-1, 1] -> logits (B, 7).

    Convs of `channels` with `kernels` ('same' padding, ReLU, 2x2 max-pool after each),
    then fully connected layers `hidden` and the action head.
    """

    def __init__(
        self,
        channels: Sequence[int] = (16, 32, 64, 128),
        kernels: Sequence[int] = (5, 5, 3, 3),
        hidden: Sequence[int] = (256, 64),
        num_actions: int = NUM_ACTIONS,
        frame_size: int = 64,
    ) -> None:
        super().__init__()
        if len(channels) != len(kernels):
            raise ValueError("policy.channels and policy.kernels must have the same length")
        layers: list[nn.Module] = []
        c_in = 3
        for c, k in zip(channels, kernels):
            layers += [nn.Conv2d(c_in, c, k, padding=k // 2), nn.ReLU(inplace=True), nn.MaxPool2d(2)]
            c_in = c
        self.features = nn.Sequential(*layers)
        side = frame_size // 2 ** len(channels)
        fc: list[nn.Module] = []
        d_in = c_in * side * side
        for d in hidden:
            fc += [nn.Linear(d_in, d), nn.ReLU(inplace=True)]
            d_in = d
        fc.append(nn.Linear(d_in, num_actions))
        self.head = nn.Sequential(nn.Flatten(), *fc)

    def forward(self, frames: torch.Tensor) -> torch.Tensor:
        return self.head(self.features(frames))

    @torch.inference_mode()
    def act(self, frames: torch.Tensor) -> torch.Tensor:
        """(B, 3, 64, 64) -> (B,) greedy actions."""
        return self.forward(frames).argmax(dim=1)
