"""Task-conditional WGAN-GP over single 64x64 frames: CRIL's first-frame generator and original DGR's state generator.

Choices beyond the paper's (DCGAN shapes, z = 100, 64 base channels, lambda_gp = 10,
n_critic = 5, lr 2e-4):

- `steps` given to `fit` counts *critic* updates; the generator steps once every
  `n_critic` of them (config key: `critic_steps`). Critic steps are what a run's wall
  time is made of, and the figures in the design notes are quoted in them.
- Adam betas (0.0, 0.9), as in the WGAN-GP paper: momentum in the critic fights the
  alternating updates the Lipschitz penalty assumes.
- Task conditioning on both sides so that every sample carries its task: the one-hot
  task is concatenated to z, and the critic is a projection discriminator
  (score = w.h + embed(task).h over its flattened 4x4 features) so that it judges
  "is this a real frame *of this task*", which is what pushes task-specific detail
  (such as the reach goal) into the generator. `conditioning="planes"` concatenates
  one-hot planes to the critic's input instead.
- The critic uses layer norm, not batch norm: the gradient penalty is per sample.
  That also lets one critic pass score real and fake frames together.
- Samples come from an exponential moving average of the generator weights (decay
  `ema_decay`, warmed up as min(decay, (1+k)/(10+k)) over generator steps k, so a short
  run is not dominated by its first weights), which removes the need to hand-pick a
  checkpoint. Batch-norm statistics of the averaged generator are re-estimated at the
  end of every `fit` (the live generator's statistics belong to other weights).

One option for speed (off in the paper's settings):

- `gp_samples`: the gradient penalty on the first `gp_samples` interpolates of each batch instead of all of
  them. The penalty's double backward is about half of a critic step on a CPU (`experiments/replay/README.md`,
  section 5); a penalty averaged over a quarter of the batch is the same expectation with more variance, and
  the Wasserstein terms still see the whole batch. `None` (the paper's) penalises every interpolate.

Three options for learning from a few frames in a few hundred steps (all off in the paper's settings):

- `augment`: differentiable augmentation of everything the critic sees (`crilx.models.diffaugment`),
  so that it cannot memorise the 20 first frames of a task.
- `task_bias`: a learned output-bias image per task (`crilx.models.dcgan.TaskBias`), set from the mean of
  a task's real frames the first time the task is fitted. The scene of a task's first frames (table, arm,
  walls) is the same in every episode; with the bias the generator draws it from its first step and its
  weights only have to learn what varies (where the object or goal is). It is a generator parameter
  (counted in `memory_bytes`), not kept data: it is trained like every other. `task_bias_modes` K > 1 keeps
  K such images a task, the means of K equal groups of its real frames along their first principal
  component, the first latent coordinate picking one: the generator starts from K scenes instead of the
  average one.
- `batch_std`: the critic sees how much the features of each task's frames in a batch spread
  (`ConditionalCritic`). With the task bias, a generator that has learned only the bias draws the task's mean
  scene for every z (variety about 0.35 of the real first frames at the quick budget); the spread is what tells
  that collapse apart from real frames, and its gradient pushes the generator's samples apart. With it on, a
  frame's score depends on the other frames of its task in the batch, so the gradient penalty is no longer
  strictly per sample (the reason the critic refuses batch norm); ProGAN trains WGAN-GP so, and the penalty's
  interpolates form groups of their own (smaller ones with `gp_samples`).
"""

from __future__ import annotations

import copy
from collections.abc import Sequence
from functools import partial

import numpy as np
import torch
from torch import nn

from crilx.frames import frames_with_tasks, render_in_batches, uint8_to_float
from crilx.models.dcgan import (
    NORMS,
    DCGANDecoder,
    DCGANEncoder,
    TaskBias,
    dcgan_initialised,
    make_generator,
    num_bytes,
    one_hot,
    seed_task_bias,
    seeded,
)
from crilx.models.diffaugment import check_policy, diff_augment
from crilx.models.registry import FRAME_GENERATORS, LogFn
from crilx.train.fit_loop import FitLoop
from crilx.train.guard import DivergenceGuard
from crilx.train.state import Checkpointed


class ConditionalGenerator(nn.Module):
    """forward: z (B, z_dim), task (B,) int -> (B, 3, 64, 64) in [-1, 1]."""

    def __init__(self, z_dim: int, num_tasks: int, base: int, task_bias: bool = False, task_bias_modes: int = 1) -> None:
        super().__init__()
        self.num_tasks = num_tasks
        self.decoder = DCGANDecoder(z_dim + num_tasks, base, norm="batch", out_activation=False)
        self.task_bias = TaskBias(num_tasks, task_bias_modes) if task_bias else None

    def forward(self, z: torch.Tensor, task: torch.Tensor) -> torch.Tensor:
        pre = self.decoder(torch.cat([z, one_hot(task, self.num_tasks)], 1))
        if self.task_bias is None:
            return torch.tanh(pre)
        # the first latent coordinate, standard normal, picks the bias image: z alone still decides the sample
        mode = self.task_bias.mode_of(z[:, 0])
        return torch.tanh(self.task_bias(pre, task, mode))


BATCH_STD = ("none", "mean", "features")
CONDITIONINGS = ("projection", "planes")
CRITIC_NORMS = tuple(n for n in NORMS if n != "batch")  # the encoder's norms but batch norm (see the critic)


def group_std(h: torch.Tensor, group: torch.Tensor) -> torch.Tensor:
    """h (B, D), group (B,) int -> (B, D): each feature's standard deviation over the samples of the row's group.

    Why per group: a critic batch mixes tasks, and real and fake halves; the spread that tells a collapsed
    generator from real data is the spread *within* one task's real frames against within its fakes. A group of
    one sample has spread 0, real or fake alike."""
    ids, inv = torch.unique(group, return_inverse=True)
    member = one_hot(inv, len(ids))  # (B, G)
    count = member.sum(0).clamp_min(1.0)[:, None]
    mean = member.T @ h / count
    # index_select for the rows' gathers: its backward is deterministic on a multi-threaded CPU (TaskBias.forward)
    var = member.T @ (h - torch.index_select(mean, 0, inv)).pow(2) / count
    return torch.index_select((var + 1e-8).sqrt(), 0, inv)


class ConditionalCritic(nn.Module):
    """forward: images (B, 3, 64, 64), task (B,) int, group (B,) int or None -> (B,) unbounded score (no sigmoid).

    `batch_std` (off in the paper's settings) gives the head the spread of the critic's features over the
    samples of each row's group (`group_std`; `group` defaults to the task): "mean" one number (ProGAN's
    minibatch standard deviation), "features" one per feature, so that the critic can score how much a batch
    of one task varies, and where, and a generator that draws one frame per task loses to the real frames."""

    def __init__(
        self, num_tasks: int, base: int, norm: str = "layer", conditioning: str = "projection", batch_std: str = "none"
    ) -> None:
        super().__init__()
        if norm == "batch":
            raise ValueError("a WGAN-GP critic may not use batch norm: the gradient penalty is per sample")
        if conditioning not in CONDITIONINGS:
            raise ValueError(f"unknown critic conditioning '{conditioning}'; known: {', '.join(CONDITIONINGS)}")
        if batch_std not in BATCH_STD:
            raise ValueError(f"unknown critic batch_std '{batch_std}'; known: {', '.join(BATCH_STD)}")
        self.num_tasks = num_tasks
        self.conditioning = conditioning
        self.batch_std = batch_std
        in_ch = 3 + (num_tasks if conditioning == "planes" else 0)
        self.encoder = DCGANEncoder(in_ch, base, norm=norm)
        extra = {"none": 0, "mean": 1, "features": self.encoder.feature_dim}[batch_std]
        self.head = nn.Linear(self.encoder.feature_dim + extra, 1)
        self.embed = nn.Embedding(num_tasks, self.encoder.feature_dim) if conditioning == "projection" else None

    def forward(self, images: torch.Tensor, task: torch.Tensor, group: torch.Tensor | None = None) -> torch.Tensor:
        if self.conditioning == "planes":
            planes = one_hot(task, self.num_tasks)[:, :, None, None].expand(-1, -1, *images.shape[2:])
            images = torch.cat([images, planes], 1)
        h = self.encoder(images).flatten(1)
        seen = h
        if self.batch_std != "none":
            spread = group_std(h, task if group is None else group)
            seen = torch.cat([h, spread.mean(1, keepdim=True) if self.batch_std == "mean" else spread], 1)
        score = self.head(seen).squeeze(1)
        if self.embed is not None:
            score = score + (self.embed(task) * h).sum(1)
        return score


@FRAME_GENERATORS.register("wgangp")
class WGANGP(Checkpointed):
    """The frame-generator role (see `crilx.models.registry.FrameGenerator`) filled by a conditional WGAN-GP."""

    CHOICES = {"conditioning": CONDITIONINGS, "critic_norm": CRITIC_NORMS, "batch_std": BATCH_STD}  # for validate

    def __init__(
        self, num_tasks: int, device: torch.device | str, seed: int,  # what the registry passes every component
        z_dim: int = 100, base_channels: int = 64,  # networks
        lambda_gp: float = 10.0, n_critic: int = 5, gp_samples: int | None = None,  # loss
        lr: float = 2e-4, betas: Sequence[float] = (0.0, 0.9),  # optimiser
        critic_norm: str = "layer", conditioning: str = "projection", batch_std: str = "none",  # critic
        augment: Sequence[str] = (), task_bias: bool = False, task_bias_modes: int = 1,  # few-frame options
        ema_decay: float = 0.999, bn_recalibration_batches: int = 8, sample_batch: int = 256,  # averaged copy, sampling
        snapshot_every: int = 100, log_every: int = 50,  # the fit loop's: guard snapshots, log records
    ) -> None:
        self.num_tasks = num_tasks
        self.device = torch.device(device)
        self.z_dim = z_dim
        self.lambda_gp = lambda_gp
        if gp_samples is not None and gp_samples < 1:
            raise ValueError(f"gp_samples must be a positive number of interpolates or None (all), got {gp_samples}")
        self.gp_samples = gp_samples
        self.n_critic = n_critic
        self.ema_decay = ema_decay
        self.bn_recalibration_batches = bn_recalibration_batches
        self.sample_batch = sample_batch
        self.augment = check_policy(augment)
        self.gen = seeded(
            seed, lambda: dcgan_initialised(
                ConditionalGenerator(z_dim, num_tasks, base_channels, task_bias, task_bias_modes)
            )
        ).to(self.device)
        self.critic = seeded(
            seed + 1, lambda: dcgan_initialised(
                ConditionalCritic(num_tasks, base_channels, critic_norm, conditioning, batch_std)
            )
        ).to(self.device)
        self.gen_ema = copy.deepcopy(self.gen)
        self.gen_ema.requires_grad_(False).eval()
        b = (float(betas[0]), float(betas[1]))
        self.opt_g = torch.optim.Adam(self.gen.parameters(), lr=lr, betas=b)
        self.opt_d = torch.optim.Adam(self.critic.parameters(), lr=lr, betas=b)
        self.rng = make_generator(self.device, seed)
        self.sample_rng = make_generator(self.device, seed + 1)
        self.critic_steps = 0  # over all fits: decides when the generator steps
        self.generator_steps = 0  # over all fits: drives the EMA warm-up
        self.guard = DivergenceGuard(
            "wgangp", [self.gen, self.critic, self.gen_ema], [self.opt_g, self.opt_d], snapshot_every=snapshot_every
        )
        self.loop = FitLoop(self.guard, log_every, rate_key="critic_samples_per_s")

    # -- training --------------------------------------------------------------
    def fit(self, frames: np.ndarray, task_ids: np.ndarray, steps: int, batch_size: int,
            progress: bool = False, log: LogFn | None = None) -> dict:
        """`steps` critic updates on frames (N, 64, 64, 3) uint8 with task_ids (N,); see the module docstring.
        The summary's `updates` are the critic's; `generator_updates` the generator's among them."""
        data, tasks = frames_with_tasks(frames, task_ids, self.device)
        seed_task_bias(self.gen, self.gen_ema, data, tasks)
        self.gen.train()
        self.critic.train()
        finish = partial(self._recalibrate_ema, tasks, batch_size)
        step = partial(self._train_step, data, tasks, batch_size)
        before = self.generator_steps
        out = self.loop.run(step, steps, batch_size, progress=progress, log=log, finish=finish)
        return {**out, "generator_updates": self.generator_steps - before}

    def _train_step(
        self, data: torch.Tensor, tasks: torch.Tensor, batch_size: int, step: int
    ) -> dict[str, torch.Tensor] | None:
        """A critic update and, every `n_critic`-th good one, a generator update (each on its own batch)."""
        idx = self._draw(len(data), batch_size)
        stats = self._critic_step(uint8_to_float(data[idx]), tasks[idx])
        if stats is None:
            return None
        self.critic_steps += 1
        if self.critic_steps % self.n_critic == 0:
            g_stats = self._generator_step(tasks[self._draw(len(data), batch_size)])
            return stats if g_stats is None else {**stats, **g_stats}
        return stats

    def _critic_step(self, real: torch.Tensor, task: torch.Tensor) -> dict[str, torch.Tensor] | None:
        """One critic update; real (B, 3, 64, 64), task (B,). None when the guard rolled back."""
        b = len(real)
        with torch.no_grad():
            fake = self.gen(self._noise(b, self.rng), task)
        real, fake = self._seen(real), self._seen(fake)
        eps = torch.rand(b, 1, 1, 1, generator=self.rng, device=self.device)
        k = b if self.gp_samples is None else min(b, self.gp_samples)
        mixed = (eps[:k] * real[:k] + (1 - eps[:k]) * fake[:k]).requires_grad_(True)
        halves = torch.cat([task, task + self.num_tasks])  # real and fake are apart for the critic's batch spread
        s_real, s_fake = self.critic(torch.cat([real, fake]), task.repeat(2), halves).split(b)
        s_mixed = self.critic(mixed, task[:k])  # apart, so that the double backward runs over these only
        (grad,) = torch.autograd.grad(s_mixed.sum(), mixed, create_graph=True)
        gp = (grad.flatten(1).norm(2, dim=1) - 1).pow(2).mean()
        distance = s_real.mean() - s_fake.mean()
        loss = -distance + self.lambda_gp * gp
        if not self.loop.update(loss, self.opt_d):
            return None
        return {"loss_d": loss.detach(), "wasserstein": distance.detach(), "gp": gp.detach()}

    def _generator_step(self, task: torch.Tensor) -> dict[str, torch.Tensor] | None:
        self.critic.requires_grad_(False)
        loss = -self.critic(self._seen(self.gen(self._noise(len(task), self.rng), task)), task).mean()
        self.critic.requires_grad_(True)
        if not self.loop.update(loss, self.opt_g):
            return None
        self.generator_steps += 1
        self._update_ema()
        return {"loss_g": loss.detach()}

    @torch.no_grad()
    def _update_ema(self) -> None:
        k = self.generator_steps
        decay = min(self.ema_decay, (1 + k) / (10 + k))
        ema, live = list(self.gen_ema.parameters()), list(self.gen.parameters())
        torch._foreach_lerp_(ema, live, 1.0 - decay)

    @torch.no_grad()
    def _recalibrate_ema(self, tasks: torch.Tensor, batch_size: int) -> None:
        """Re-estimate the averaged generator's batch-norm statistics on batches drawn like training ones."""
        bns = [m for m in self.gen_ema.modules() if isinstance(m, nn.BatchNorm2d)]
        for m in bns:
            m.reset_running_stats()
            m.momentum = None  # cumulative average over the recalibration batches
        self.gen_ema.train()
        for _ in range(self.bn_recalibration_batches):
            task = tasks[self._draw(len(tasks), batch_size)]  # indices before noise: the stream's order
            self.gen_ema(self._noise(batch_size, self.rng), task)
        for m in bns:
            m.momentum = 0.1
        self.gen_ema.eval()

    def _seen(self, images: torch.Tensor) -> torch.Tensor:
        """What the critic is shown of `images`: themselves, or their differentiable augmentation."""
        return diff_augment(images, self.augment, self.rng) if self.augment else images

    def _draw(self, n: int, batch_size: int) -> torch.Tensor:
        """(batch_size,) indices into n training frames, from the training stream."""
        return torch.randint(n, (batch_size,), generator=self.rng, device=self.device)

    def _noise(self, n: int, rng: torch.Generator) -> torch.Tensor:
        return torch.randn(n, self.z_dim, generator=rng, device=self.device)

    # -- sampling --------------------------------------------------------------
    def sample(self, n: int, task_id: int) -> np.ndarray:
        """(n, 64, 64, 3) uint8 frames of task `task_id`, from the averaged generator, `sample_batch` at a time."""
        return render_in_batches(n, task_id, self.num_tasks, self.sample_batch, self.device, self._render)

    def _render(self, task: torch.Tensor) -> torch.Tensor:
        return self.gen_ema(self._noise(len(task), self.sample_rng), task)

    # -- state -----------------------------------------------------------------
    def state_dict(self) -> dict:
        return {**super().state_dict(), "critic_steps": self.critic_steps, "generator_steps": self.generator_steps}

    def load_state_dict(self, state: dict) -> None:
        self.critic_steps = int(state["critic_steps"])
        self.generator_steps = int(state["generator_steps"])
        super().load_state_dict(state)

    def _parts(self) -> dict:
        return {"gen": self.gen, "gen_ema": self.gen_ema, "critic": self.critic, "opt_g": self.opt_g,
                "opt_d": self.opt_d, "rng": self.rng, "sample_rng": self.sample_rng}

    def memory_bytes(self) -> int:
        """Generator, averaged generator and critic (all three are needed to go on training after a task)."""
        return num_bytes(self.gen, self.gen_ema, self.critic)
