"""Task-conditional convolutional VAE over single frames: a cheaper, stable alternative to the WGAN-GP.

It has no adversarial game to balance, so it converges within a short CPU budget
and never collapses, at the price of blur. The task enters both sides: its one-hot
joins the encoder's flattened features before the posterior head and joins z at
the decoder's input, so the prior N(0, I) is shared and the task alone decides
what a sample shows.

Loss per frame (pixels in [-1, 1]): sum of squared errors / (2 sigma^2) + beta * KL,
i.e. a Gaussian likelihood with fixed standard deviation `sigma`. A small sigma
weights detail (such as the one- or two-pixel reach goal) against the prior more.
`steps` given to `fit` counts optimiser updates.

The prior is per task, N(m_t, I): nothing forces a decoder to read its task input
when the encoder can put the task's look into z instead (early in training it
does), and then prior draws for one task would show another. m_t is kept at the
running mean of task t's posterior means, which is the KL-optimal prior mean, so
draws for task t land where task t's frames are encoded whichever path the
decoder uses.
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import partial

import numpy as np
import torch
from torch import nn

from crilx.frames import frames_with_tasks, render_in_batches, uint8_to_float
from crilx.models.dcgan import DCGANDecoder, DCGANEncoder, dcgan_initialised, make_generator, num_bytes, one_hot, seeded
from crilx.models.registry import FRAME_GENERATORS, LogFn
from crilx.train.fit_loop import FitLoop
from crilx.train.guard import DivergenceGuard
from crilx.train.state import Checkpointed


class ConditionalVAENet(nn.Module):
    """encode: (B, 3, 64, 64), task (B,) -> mu, logvar (B, z_dim); decode: z (B, z_dim), task (B,) -> (B, 3, 64, 64)."""

    def __init__(self, z_dim: int, num_tasks: int, base: int) -> None:
        super().__init__()
        self.num_tasks = num_tasks
        self.encoder = DCGANEncoder(3, base, norm="batch")
        self.posterior = nn.Linear(self.encoder.feature_dim + num_tasks, 2 * z_dim)
        self.decoder = DCGANDecoder(z_dim + num_tasks, base, norm="batch")
        self.register_buffer("prior_mean", torch.zeros(num_tasks, z_dim))

    @torch.no_grad()
    def update_prior(self, mu: torch.Tensor, task: torch.Tensor, momentum: float) -> None:
        """Move m_t toward the mean of this batch's posterior means of task t; mu (B, z_dim), task (B,)."""
        sums = torch.zeros_like(self.prior_mean).index_add_(0, task, mu)
        counts = torch.bincount(task, minlength=self.num_tasks).to(mu.dtype)
        seen = counts > 0
        batch_mean = sums[seen] / counts[seen, None]
        self.prior_mean[seen] = torch.lerp(self.prior_mean[seen], batch_mean, momentum)

    def encode(self, images: torch.Tensor, task: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        h = torch.cat([self.encoder(images).flatten(1), one_hot(task, self.num_tasks)], 1)
        mu, logvar = self.posterior(h).chunk(2, dim=1)
        return mu, logvar.clamp(-12.0, 8.0)

    def decode(self, z: torch.Tensor, task: torch.Tensor) -> torch.Tensor:
        return self.decoder(torch.cat([z, one_hot(task, self.num_tasks)], 1))


@FRAME_GENERATORS.register("vae")
class ConditionalVAE(Checkpointed):
    """The frame-generator role (see `crilx.models.registry.FrameGenerator`) filled by a conditional VAE."""

    def __init__(
        self, num_tasks: int, device: torch.device | str, seed: int,  # what the registry passes every component
        z_dim: int = 64, base_channels: int = 64,  # networks
        sigma: float = 0.1, beta: float = 1.0, prior_momentum: float = 0.05,  # loss and prior
        lr: float = 1e-3, betas: Sequence[float] = (0.9, 0.999),  # optimiser
        sample_batch: int = 256,  # sampling
        snapshot_every: int = 100, log_every: int = 50,  # the fit loop's: guard snapshots, log records
    ) -> None:
        self.num_tasks = num_tasks
        self.device = torch.device(device)
        self.z_dim = z_dim
        self.recon_weight = 1.0 / (2.0 * sigma**2)
        self.beta = beta
        self.prior_momentum = prior_momentum
        self.sample_batch = sample_batch
        self.net = seeded(seed, lambda: dcgan_initialised(ConditionalVAENet(z_dim, num_tasks, base_channels))).to(
            self.device
        )
        self.opt = torch.optim.Adam(self.net.parameters(), lr=lr, betas=(float(betas[0]), float(betas[1])))
        self.rng = make_generator(self.device, seed)
        self.sample_rng = make_generator(self.device, seed + 1)
        self.guard = DivergenceGuard("vae", [self.net], [self.opt], snapshot_every=snapshot_every)
        self.loop = FitLoop(self.guard, log_every)

    def fit(self, frames: np.ndarray, task_ids: np.ndarray, steps: int, batch_size: int,
            progress: bool = False, log: LogFn | None = None) -> dict:
        """`steps` updates on frames (N, 64, 64, 3) uint8 with task_ids (N,)."""
        data, tasks = frames_with_tasks(frames, task_ids, self.device)
        self.net.train()
        step = partial(self._train_step, data, tasks, batch_size)
        return self.loop.run(step, steps, batch_size, progress=progress, log=log)

    def _train_step(
        self, data: torch.Tensor, tasks: torch.Tensor, batch_size: int, step: int
    ) -> dict[str, torch.Tensor] | None:
        """One update on a batch drawn uniformly; the task priors follow its posterior means. None if rolled back."""
        idx = torch.randint(len(data), (batch_size,), generator=self.rng, device=self.device)
        x, task = uint8_to_float(data[idx]), tasks[idx]
        mu, logvar = self.net.encode(x, task)
        z = mu + torch.randn(mu.shape, generator=self.rng, device=self.device) * (0.5 * logvar).exp()
        recon = self.net.decode(z, task)
        sse = (recon - x).pow(2).flatten(1).sum(1).mean()
        self.net.update_prior(mu.detach(), task, self.prior_momentum)
        prior = self.net.prior_mean[task]
        kl = 0.5 * ((mu - prior).pow(2) + logvar.exp() - 1.0 - logvar).sum(1).mean()
        loss = self.recon_weight * sse + self.beta * kl
        if not self.loop.update(loss, self.opt):
            return None
        return {"loss": loss.detach(), "recon_mse": sse.detach() / x[0].numel(), "kl": kl.detach()}

    def sample(self, n: int, task_id: int) -> np.ndarray:
        """(n, 64, 64, 3) uint8: decoder means of draws from task `task_id`'s prior, `sample_batch` at a time."""
        self.net.eval()
        return render_in_batches(n, task_id, self.num_tasks, self.sample_batch, self.device, self._render)

    def _render(self, task: torch.Tensor) -> torch.Tensor:
        noise = torch.randn(len(task), self.z_dim, generator=self.sample_rng, device=self.device)
        return self.net.decode(self.net.prior_mean[task] + noise, task)

    def _parts(self) -> dict:
        return {"net": self.net, "opt": self.opt, "rng": self.rng, "sample_rng": self.sample_rng}

    def memory_bytes(self) -> int:
        """Encoder and decoder (the encoder is kept to go on training after a task)."""
        return num_bytes(self.net)
