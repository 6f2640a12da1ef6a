"""The networks of the MoCoGAN video generator: a recurrent motion model, one frame generator, and two critics.

Tulyakov et al. (CVPR 2018) split a clip's latent into a content code held fixed
over the clip and motion codes produced one per step by a GRU over noise; a
single image generator renders each step. Since frames come from a recurrent
net, a clip of any length can be drawn, which is what replaying whole
demonstrations of 23 to 124 steps needs. Both critics see the task through a
projection head (Miyato & Koyama 2018) in place of MoCoGAN's categorical
InfoGAN loss: the critic then judges "a real frame *of this task*", which is
what makes the task one-hot binding rather than a hint. Critics use per-sample
layer norm, since the WGAN-GP penalty is defined per sample.
"""

from __future__ import annotations

import itertools

import torch
from torch import nn

from crilx.frames import uint8_to_float
from crilx.models.dcgan import DCGANDecoder, DCGANEncoder, TaskBias, dcgan_init, one_hot

# Each of the video critic's four 3D convolutions has a temporal kernel of 4 without padding (as in
# MoCoGAN) and so shortens a clip by 3 frames; a clip must leave at least one frame after them.
VIDEO_TIME_SHRINK = 12
MIN_CLIP_LEN = VIDEO_TIME_SHRINK + 1


class ProjectionHead(nn.Module):
    """Critic output conditioned on the task: a linear score plus <embed(task), features>.

    forward: features (B, F), task (B,) int -> (B,) scores.
    """

    def __init__(self, feature_dim: int, num_tasks: int) -> None:
        super().__init__()
        self.linear = nn.Linear(feature_dim, 1)
        self.embed = nn.Embedding(num_tasks, feature_dim)
        nn.init.normal_(self.embed.weight, 0.0, 0.02)

    def forward(self, features: torch.Tensor, task: torch.Tensor) -> torch.Tensor:
        return self.linear(features).squeeze(1) + (self.embed(task) * features).sum(1)


class MotionGRU(nn.Module):
    """Motion codes z_m(1..L) from a GRU over per-step noise, started from a random hidden state.

    The task one-hot joins the noise at every step, so that the dynamics (which axis moves when,
    when the episode stops) can differ between tasks, not only the rendering.

    forward: noise (B, L, dim_noise), task (B,) int, h0 (B, dim_motion) -> (B, L, dim_motion).
    """

    def __init__(self, dim_motion: int, dim_noise: int, num_tasks: int) -> None:
        super().__init__()
        self.num_tasks = num_tasks
        self.gru = nn.GRU(dim_noise + num_tasks, dim_motion, batch_first=True)

    def forward(self, noise: torch.Tensor, task: torch.Tensor, h0: torch.Tensor) -> torch.Tensor:
        cond = one_hot(task, self.num_tasks)[:, None, :].expand(-1, noise.shape[1], -1)
        out, _ = self.gru(torch.cat([noise, cond], 2), h0[None])
        return out


class TaskBiasVideo(TaskBias):
    """A task's output bias as a short video: `phases` bias images, one for each evenly spaced point of its
    demonstrations (from the first frame to the last), a frame at phase p adding the two nearest, interpolated.

    Why: `TaskBias` gives a GAN the scene from its first step; a video generator with one bias image a clip draws
    that scene standing still, and 200 critic steps (40 generator updates) teach its motion GRU no motion, so
    tdgr replayed the first pose for the whole trajectory (`experiments/replay/README.md`, section 25). The
    means at each phase draw the arm along the task's path from the start. With `modes` K > 1 the episodes fall
    into K equal groups along the first principal component of their phase frames (for reach, where the arm
    goes), each group's phase means a video: a summary of N/K episodes, never fewer than two, like `TaskBias`'s
    group means. Memory: K x phases images a task, counted with the generator's weights.
    """

    def __init__(self, num_tasks: int, modes: int = 1, phases: int = 16) -> None:
        super().__init__(num_tasks, modes)
        if phases < 2:
            raise ValueError(f"a bias video needs at least 2 phases, got {phases}")
        self.phases = int(phases)
        self.bias = nn.Parameter(torch.zeros(num_tasks * self.modes, self.phases, 3, *self.bias.shape[-2:]))

    def forward(self, pre: torch.Tensor, task: torch.Tensor, mode: torch.Tensor | None = None,
                phase: torch.Tensor | None = None) -> torch.Tensor:
        """pre (B, 3, 64, 64), task (B,), mode (B,) or None, phase (B,) float in [0, phases - 1]."""
        if phase is None:
            raise ValueError("a bias video needs each frame's phase")
        rows = (task * self.modes + (0 if mode is None else mode)) * self.phases
        lo = phase.floor().long().clamp_(0, self.phases - 1)
        hi = (lo + 1).clamp_(max=self.phases - 1)
        frac = (phase - lo).clamp(0.0, 1.0)[:, None, None, None]
        flat = self.bias.flatten(0, 1)  # (tasks * modes * phases, 3, 64, 64); index_select as TaskBias, for the bits
        a, b = torch.index_select(flat, 0, rows + lo), torch.index_select(flat, 0, rows + hi)
        return pre + a + frac * (b - a)

    @torch.no_grad()
    def set_from_videos(self, videos: torch.Tensor, tasks: torch.Tensor) -> list[int]:
        """videos (E, phases, 64, 64, 3) uint8, each an episode at the phases, with tasks (E,): set the bias of
        each task not set before; the tasks set."""
        return self.set_tasks(tasks, lambda t: uint8_to_float(videos[tasks == t].flatten(0, 1)).unflatten(
            0, (-1, self.phases)))  # (E, phases, 3, 64, 64): the groups are of whole episodes


class VideoGenerator(nn.Module):
    """Latents of whole clips, and frames rendered from them.

    A clip's per-step latent is [z_content, z_motion(t), one-hot task]; `latents` draws them,
    `render` turns any set of them into frames, so that a caller can render only the steps it needs
    (trajectories of unequal length) in chunks that fit memory.
    """

    def __init__(self, num_tasks: int, dim_content: int = 50, dim_motion: int = 10, base: int = 64,
                 task_bias: bool = False, task_bias_modes: int = 1, task_bias_phases: int = 0) -> None:
        """`task_bias_phases` P > 0: the task bias is a video of P phase images (`TaskBiasVideo`), and a
        rendered frame needs its phase."""
        super().__init__()
        self.num_tasks, self.dim_content, self.dim_motion = num_tasks, dim_content, dim_motion
        self.motion = MotionGRU(dim_motion, dim_motion, num_tasks)
        self.frames = DCGANDecoder(self.latent_dim, base=base, out_channels=3, norm="batch", out_activation=False)
        self.frames.apply(dcgan_init)
        if not task_bias:
            self.task_bias = None
        elif task_bias_phases:
            self.task_bias = TaskBiasVideo(num_tasks, task_bias_modes, task_bias_phases)
        else:
            self.task_bias = TaskBias(num_tasks, task_bias_modes)  # (crilx.models.dcgan)

    @property
    def latent_dim(self) -> int:
        return self.dim_content + self.dim_motion + self.num_tasks

    def latents(self, task: torch.Tensor, length: int, rng: torch.Generator) -> torch.Tensor:
        """task (B,) int -> (B, length, latent_dim): one content code per clip, one motion code per step."""
        b, dev = task.shape[0], task.device
        content = torch.randn(b, self.dim_content, device=dev, generator=rng)
        h0 = torch.randn(b, self.dim_motion, device=dev, generator=rng)
        noise = torch.randn(b, length, self.dim_motion, device=dev, generator=rng)
        motion = self.motion(noise, task, h0)
        cond = one_hot(task, self.num_tasks)
        per_step = [content[:, None, :].expand(-1, length, -1), motion, cond[:, None, :].expand(-1, length, -1)]
        return torch.cat(per_step, 2)

    def render(self, latents: torch.Tensor, phase: torch.Tensor | None = None) -> torch.Tensor:
        """(M, latent_dim) -> (M, 3, 64, 64) frames in [-1, 1]; `phase` (M,), each frame's step in its clip, for a
        bias video."""
        pre = self.frames(latents)
        if self.task_bias is not None:
            # the latent ends with the one-hot task; its first coordinate, the clip's content code, picks the bias image
            task, mode = latents[:, -self.num_tasks :].argmax(1), self.task_bias.mode_of(latents[:, 0])
            pre = self.task_bias(pre, task, mode, phase)
        return torch.tanh(pre)

    def clips(self, task: torch.Tensor, length: int, rng: torch.Generator) -> torch.Tensor:
        """task (B,) int -> (B, 3, length, 64, 64) clips in [-1, 1], the layout Conv3d expects."""
        z = self.latents(task, length, rng)
        b = z.shape[0]
        phase = torch.arange(length, device=z.device, dtype=z.dtype).repeat(b)
        frames = self.render(z.reshape(b * length, -1), phase)
        return frames.view(b, length, 3, 64, 64).transpose(1, 2)


class ImageCritic(nn.Module):
    """WGAN critic on single frames: the DCGAN encoder ladder, then a task projection head.

    forward: images (B, 3, 64, 64), task (B,) int -> (B,) scores.
    """

    def __init__(self, num_tasks: int, base: int = 64) -> None:
        super().__init__()
        self.encoder = DCGANEncoder(3, base=base, norm="layer")
        self.head = ProjectionHead(self.encoder.feature_dim, num_tasks)
        self.apply(dcgan_init)

    def forward(self, images: torch.Tensor, task: torch.Tensor) -> torch.Tensor:
        return self.head(self.encoder(images).flatten(1), task)


class VideoCritic(nn.Module):
    """WGAN critic on clips: MoCoGAN's 3D-convolution ladder (kernel 4, stride 1 in time, 2 in space).

    What is left of time after the ladder is averaged, so the critic accepts any clip of at least
    MIN_CLIP_LEN frames; the 4x4 spatial map is kept whole, as DCGAN's last 4x4 convolution would.

    forward: clips (B, 3, T, 64, 64), task (B,) int -> (B,) scores.
    """

    def __init__(self, num_tasks: int, base: int = 64) -> None:
        super().__init__()
        chans = [3, base, base * 2, base * 4, base * 8]
        layers: list[nn.Module] = []
        for i, (cin, cout) in enumerate(itertools.pairwise(chans)):
            layers.append(nn.Conv3d(cin, cout, 4, stride=(1, 2, 2), padding=(0, 1, 1), bias=i == 0))
            if i:
                layers.append(nn.GroupNorm(1, cout))
            layers.append(nn.LeakyReLU(0.2, True))
        self.net = nn.Sequential(*layers)
        self.head = ProjectionHead(chans[-1] * 16, num_tasks)
        self.apply(_init3d)

    def forward(self, clips: torch.Tensor, task: torch.Tensor) -> torch.Tensor:
        if clips.shape[2] < MIN_CLIP_LEN:
            raise ValueError(f"the video critic needs clips of at least {MIN_CLIP_LEN} frames, got {clips.shape[2]}")
        h = self.net(clips).mean(2)
        return self.head(h.flatten(1), task)


def _init3d(module: nn.Module) -> None:
    """DCGAN's N(0, 0.02) initialisation extended to 3D convolutions and 5D layer norm."""
    if isinstance(module, nn.Conv3d):
        nn.init.normal_(module.weight, 0.0, 0.02)
        if module.bias is not None:
            nn.init.zeros_(module.bias)
    else:
        dcgan_init(module)
