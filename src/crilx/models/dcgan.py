"""DCGAN-shaped 64x64 building blocks shared by every image model.

The paper's generator, critic, VAE and predictor are all the same ladder of
4x4 stride-2 convolutions (64 -> 32 -> 16 -> 8 -> 4) with channels doubling from a
base width; writing it once keeps every model's shape in step with the paper.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TypeVar

import torch
from torch import nn

from crilx.frames import uint8_to_float

IMAGE_SIZE = 64
NORMS = ("batch", "layer", "none")
T = TypeVar("T")
M = TypeVar("M", bound=nn.Module)


def _norm(kind: str, channels: int) -> nn.Module:
    """Batch norm for generators; layer norm (one group over C, H, W per sample) for a WGAN-GP critic,
    whose gradient penalty is defined per sample and so must not mix samples through batch statistics."""
    if kind == "batch":
        return nn.BatchNorm2d(channels)
    if kind == "layer":
        return nn.GroupNorm(1, channels)
    if kind == "none":
        return nn.Identity()
    raise ValueError(f"unknown norm '{kind}'; known: {', '.join(NORMS)}")


class DCGANDecoder(nn.Module):
    """A vector to a 64x64 image: ConvTranspose 4x4 from 1x1 to 4x4 with 8*base channels, then
    halving channels while doubling resolution up to `out_channels` at 64x64.

    forward: (B, in_dim) -> (B, out_channels, 64, 64); tanh in [-1, 1] unless `out_activation` is False.

    `skip_channels` (4x4, 8x8, 16x16, 32x32; a U-Net's encoder levels, `DCGANEncoder.levels` reversed) makes each
    upsampling convolution also read the features passed to `forward` at its input's resolution.
    """

    def __init__(
        self, in_dim: int, base: int = 64, out_channels: int = 3, norm: str = "batch", out_activation: bool = True,
        skip_channels: list[int] | None = None,
    ) -> None:
        super().__init__()
        chans = [base * 8, base * 4, base * 2, base]
        extra = list(skip_channels) if skip_channels is not None else [0] * len(chans)
        if len(extra) != len(chans):
            raise ValueError(f"skip_channels needs {len(chans)} levels (4x4 to 32x32), got {len(extra)}")
        layers: list[nn.Module] = [
            nn.ConvTranspose2d(in_dim, chans[0], 4, 1, 0, bias=norm == "none"),
            _norm(norm, chans[0]),
            nn.ReLU(True),
        ]
        for cin, cout, add in zip(chans[:-1], chans[1:], extra[:-1], strict=False):
            layers += [
                nn.ConvTranspose2d(cin + add, cout, 4, 2, 1, bias=norm == "none"), _norm(norm, cout), nn.ReLU(True)
            ]
        layers.append(nn.ConvTranspose2d(chans[-1] + extra[-1], out_channels, 4, 2, 1))
        if out_activation:
            layers.append(nn.Tanh())
        self.net = nn.Sequential(*layers)
        self.in_dim = in_dim
        # layer index -> which skip it reads: every upsampling convolution but the first (1x1 -> 4x4)
        ups = [i for i, m in enumerate(self.net) if isinstance(m, nn.ConvTranspose2d)][1:]
        self.skip_at = {i: k for k, i in enumerate(ups)} if skip_channels is not None else {}

    def forward(self, code: torch.Tensor, skips: list[torch.Tensor] | None = None) -> torch.Tensor:
        x = code.view(code.shape[0], self.in_dim, 1, 1)
        if not self.skip_at:
            return self.net(x)
        if skips is None:
            raise ValueError("this decoder was built with skip connections; pass the encoder's levels")
        for i, layer in enumerate(self.net):
            if i in self.skip_at:
                x = torch.cat([x, skips[self.skip_at[i]]], 1)
            x = layer(x)
        return x


class DCGANEncoder(nn.Module):
    """A 64x64 image to features: 4x4 stride-2 convs with LeakyReLU 0.2 from `base` channels doubling to
    8*base at 4x4 (no norm on the first layer, as in DCGAN).

    forward: (B, in_channels, 64, 64) -> (B, 8*base, 4, 4); `feature_dim` says 8*base*16 once flattened.
    """

    def __init__(self, in_channels: int = 3, base: int = 64, norm: str = "batch") -> None:
        super().__init__()
        chans = [base, base * 2, base * 4, base * 8]
        layers: list[nn.Module] = [nn.Conv2d(in_channels, chans[0], 4, 2, 1), nn.LeakyReLU(0.2, True)]
        for cin, cout in zip(chans[:-1], chans[1:], strict=False):
            layers += [nn.Conv2d(cin, cout, 4, 2, 1, bias=norm == "none"), _norm(norm, cout), nn.LeakyReLU(0.2, True)]
        self.net = nn.Sequential(*layers)
        self.out_channels = chans[-1]
        self.feature_dim = chans[-1] * 4 * 4
        self.level_channels = chans

    def forward(self, images: torch.Tensor) -> torch.Tensor:
        return self.net(images)

    def levels(self, images: torch.Tensor) -> list[torch.Tensor]:
        """The features after each stride-2 level, 32x32 to 4x4 (the last is `forward`'s output): a U-Net's skips."""
        out, x = [], images
        for layer in self.net:
            x = layer(x)
            if isinstance(layer, nn.LeakyReLU):
                out.append(x)
        return out


class TaskBias(nn.Module):
    """A learned output-bias image per task, added to a generator's pre-tanh output; optionally a few per task.

    Why: every first frame (and most frames) of a task show the same scene -- table, arm, walls, the
    object -- so a generator that starts from the task's mean real frame draws the scene from its first
    step, and its weights only have to learn what varies. `set_from` initialises a task's bias once, the
    first time real frames of it are seen (atanh of their mean, so that tanh gives the mean back); after
    that it is trained like any weight, and kept in the state like any weight: 3 x 64 x 64 numbers a task.

    With `modes` = K > 1 a task holds K bias images: the means of K equal groups of its real frames, grouped
    along the frames' first principal component (for a task whose object moves between episodes, where the
    object lies). Why: a generator that has learned only its bias draws one scene a task, the average over
    every episode's object place, and its replay then teaches the policy the path to one average object
    (`experiments/replay/README.md`, section 10). K group means start it from K places instead, and the first
    latent coordinate picks one (`mode_of`, each with probability 1/K), so every sample is still drawn from z
    and the task alone. Each image averages N/K frames, never fewer than two (K is lowered where a task has
    fewer than 2K frames): a summary of the task's frames, like the mean, not kept frames. The memory is K
    images a task, counted with the generator's weights.
    """

    def __init__(self, num_tasks: int, modes: int = 1) -> None:
        super().__init__()
        if modes < 1:
            raise ValueError(f"task bias modes must be a positive number, got {modes}")
        self.modes = int(modes)
        self.bias = nn.Parameter(torch.zeros(num_tasks * self.modes, 3, IMAGE_SIZE, IMAGE_SIZE))
        self.register_buffer("is_set", torch.zeros(num_tasks, dtype=torch.bool))

    def forward(self, pre: torch.Tensor, task: torch.Tensor, mode: torch.Tensor | None = None,
                phase: torch.Tensor | None = None) -> torch.Tensor:
        """`phase`, each frame's place in its clip, is for a bias video (`crilx.models.mocogan_nets.TaskBiasVideo`):
        one image a task has none."""
        # index_select, not bias[rows]: the latter's backward scatters with accumulation, whose sums over repeated
        # rows come in a thread-dependent order on a multi-threaded CPU (a fit then differs run to run); this one
        # adds them in batch order, the order one thread uses, so both give the same bits
        rows = task * self.modes + (0 if mode is None else mode)
        return pre + torch.index_select(self.bias, 0, rows)

    def mode_of(self, z0: torch.Tensor) -> torch.Tensor | None:
        """z0 (B,) standard normal -> (B,) the bias image each sample starts from, uniform over the K; None with
        a single bias image a task."""
        if self.modes == 1:
            return None
        return (torch.special.ndtr(z0) * self.modes).long().clamp_(0, self.modes - 1)

    @torch.no_grad()
    def set_from(self, images: torch.Tensor, tasks: torch.Tensor) -> list[int]:
        """images (N, 64, 64, 3) uint8 with tasks (N,): set the bias of each task not set before; the tasks set."""
        return self.set_tasks(tasks, lambda t: uint8_to_float(images[tasks == t]))

    @torch.no_grad()
    def set_tasks(self, tasks: torch.Tensor, samples: Callable[[int], torch.Tensor]) -> list[int]:
        """Set the bias of each of `tasks` not set before to the K group means of `samples(task)` (N, *bias image
        shape) floats in [-1, 1]; the tasks set."""
        fresh = [int(t) for t in torch.unique(tasks) if not self.is_set[int(t)]]
        for t in fresh:
            centres = principal_group_means(samples(t), self.modes)
            self.bias[t * self.modes : (t + 1) * self.modes] = torch.atanh(centres.clamp(-0.95, 0.95))
            self.is_set[t] = True
        return fresh

    @torch.no_grad()
    def copy_tasks(self, other: TaskBias, tasks: list[int]) -> None:
        """Take `other`'s bias for `tasks` (an averaged copy of a generator follows its live one's initialisation)."""
        for t in tasks:
            rows = slice(t * self.modes, (t + 1) * self.modes)
            self.bias[rows] = other.bias[rows]
            self.is_set[t] = True


def principal_group_means(frames: torch.Tensor, k: int) -> torch.Tensor:
    """frames (N, ...) -> (k, ...): the means of k equal groups of the frames in the order of their first
    principal component; with fewer than 2k frames, N // 2 groups (at least one), repeated in turn to fill k.
    k = 1 is the mean of all."""
    if k == 1 or len(frames) < 4:
        return frames.mean(0, keepdim=True).expand(k, *frames.shape[1:]).clone()
    flat = frames.flatten(1).double()
    centred = flat - flat.mean(0)
    _, _, vh = torch.linalg.svd(centred, full_matrices=False)
    order = torch.argsort(centred @ vh[0])
    groups = torch.tensor_split(order, min(k, len(frames) // 2))
    means = torch.stack([frames[g].mean(0) for g in groups])
    return means[torch.arange(k) % len(means)]


def seed_task_bias(live: nn.Module, averaged: nn.Module, images: torch.Tensor, tasks: torch.Tensor) -> None:
    """Set the live generator's bias of each task seen for the first time, and its averaged copy's to the same;
    a no-op for a generator without a task bias."""
    if live.task_bias is not None:
        averaged.task_bias.copy_tasks(live.task_bias, live.task_bias.set_from(images, tasks))


def dcgan_init(module: nn.Module) -> None:
    """DCGAN's initialisation (N(0, 0.02) convs, linears and embeddings, N(1, 0.02) norm scales), which its published
    learning rate and betas were tuned for; apply with `model.apply(dcgan_init)`."""
    if isinstance(module, (nn.Conv2d, nn.ConvTranspose2d, nn.Linear)):
        nn.init.normal_(module.weight, 0.0, 0.02)
        if module.bias is not None:
            nn.init.zeros_(module.bias)
    elif isinstance(module, nn.Embedding):
        nn.init.normal_(module.weight, 0.0, 0.02)
    elif isinstance(module, (nn.BatchNorm2d, nn.GroupNorm)) and module.weight is not None:
        nn.init.normal_(module.weight, 1.0, 0.02)
        nn.init.zeros_(module.bias)


def dcgan_initialised(module: M) -> M:
    """`module` with `dcgan_init` applied to every layer, for use inside `seeded`."""
    module.apply(dcgan_init)
    return module


def one_hot(ids: torch.Tensor, num: int) -> torch.Tensor:
    """(B,) int -> (B, num) float one-hot on the same device."""
    return nn.functional.one_hot(ids.long(), num).float()


def num_bytes(*modules: nn.Module) -> int:
    """Bytes of parameters and buffers (batch-norm statistics included) of the given modules."""
    return int(sum(t.numel() * t.element_size() for m in modules for t in [*m.parameters(), *m.buffers()]))


def seeded(seed: int, build: Callable[[], T]) -> T:
    """Build modules under `seed` without disturbing the caller's global RNG, so that a
    model's initial weights depend on its own seed alone."""
    with torch.random.fork_rng(devices=[]):
        torch.manual_seed(seed)
        return build()


def make_generator(device: torch.device, seed: int) -> torch.Generator:
    """A torch RNG on `device` for batch indices and noise, whose state a model saves to resume exactly."""
    gen = torch.Generator(device=device)
    gen.manual_seed(seed)
    return gen
