"""Policies from a 64x64 RGB frame to logits over the 7 discrete actions: the paper's CNN and two encoders that
keep where things are in the frame (the decisions of the tasks hinge on a gripper a pixel or two off its target)."""

from __future__ import annotations

import math
from collections.abc import Sequence

import torch
from torch import nn

from crilx.registry import Registry
from crilx.sim.actions import NUM_ACTIONS

POLICIES: Registry[nn.Module] = Registry("policy")


@POLICIES.register("cnn")
class CNNPolicy(nn.Module):
    """frames (B, 3, 64, 64) float in [-1, 1] -> logits (B, 7).

    Convs of `channels` with `kernels` ('same' padding, then a 2x2 max-pool and a ReLU after each),
    then fully connected layers `hidden` and the action head. The paper's order is ReLU then pool; pooling first
    is the same function with the same gradients to the bit (max and ReLU commute, and a window whose max is not
    positive passes no gradient either way), with the ReLU and its backward on a quarter of the pixels.
    """

    extra_channels = 0  # input channels beside RGB (CoordConv adds two)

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
        c_in = 3 + self.extra_channels
        for c, k in zip(channels, kernels):
            layers += [nn.Conv2d(c_in, c, k, padding=k // 2), nn.MaxPool2d(2), nn.ReLU(inplace=True)]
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


def _coords(frames: torch.Tensor) -> torch.Tensor:
    """(B, 2, H, W): each pixel's column and row in [-1, 1]."""
    b, _, h, w = frames.shape
    ys = torch.linspace(-1, 1, h, device=frames.device, dtype=frames.dtype)
    xs = torch.linspace(-1, 1, w, device=frames.device, dtype=frames.dtype)
    grid = torch.stack(torch.meshgrid(xs, ys, indexing="xy"))
    return grid.expand(b, 2, h, w)


@POLICIES.register("coordconv")
class CoordConvPolicy(CNNPolicy):
    """The paper's CNN with two input channels holding each pixel's coordinates (CoordConv, Liu et al. 2018):
    a filter can then respond to where it is, not only to what it sees, which max-pooling otherwise blurs."""

    extra_channels = 2

    def forward(self, frames: torch.Tensor) -> torch.Tensor:
        return self.head(self.features(torch.cat([frames, _coords(frames)], dim=1)))


@POLICIES.register("keypoints")
class KeypointPolicy(nn.Module):
    """Convs without pooling, then a spatial softmax (Levine et al. 2016): each of `keypoints` feature maps becomes
    the expected (x, y) of its activation, a sub-pixel position, and an MLP maps the positions to action logits."""

    def __init__(
        self,
        channels: Sequence[int] = (32, 64, 64),
        kernels: Sequence[int] = (5, 3, 3),
        strides: Sequence[int] = (2, 1, 1),
        keypoints: int = 32,
        hidden: Sequence[int] = (256, 64),
        num_actions: int = NUM_ACTIONS,
        frame_size: int = 64,
    ) -> None:
        super().__init__()
        if not len(channels) == len(kernels) == len(strides):
            raise ValueError("policy.channels, policy.kernels and policy.strides must have the same length")
        layers: list[nn.Module] = []
        c_in = 3
        for c, k, s in zip(channels, kernels, strides):
            layers += [nn.Conv2d(c_in, c, k, stride=s, padding=k // 2, padding_mode="replicate"), nn.ReLU(inplace=True)]
            c_in = c
        layers.append(nn.Conv2d(c_in, keypoints, 1))
        self.features = nn.Sequential(*layers)
        # a sharp softmax from the start: at temperature 1 the maps of a fresh net are near uniform and every point
        # sits at the centre (a dot-position probe learned nothing in 150 steps; at 0.01 it reached 0.97)
        self.log_temperature = nn.Parameter(torch.tensor(math.log(0.01)))
        fc: list[nn.Module] = []
        d_in = 2 * keypoints
        for d in hidden:
            fc += [nn.Linear(d_in, d), nn.ReLU(inplace=True)]
            d_in = d
        fc.append(nn.Linear(d_in, num_actions))
        self.head = nn.Sequential(*fc)

    def forward(self, frames: torch.Tensor) -> torch.Tensor:
        maps = self.features(frames)
        b, k, h, w = maps.shape
        attention = (maps.flatten(2) / self.log_temperature.exp()).softmax(dim=2)  # (B, K, H*W)
        grid = _coords(maps[:, :1]).flatten(2)[0]  # (2, H*W)
        points = torch.einsum("bkn,cn->bkc", attention, grid).flatten(1)  # (B, 2K)
        return self.head(points)
