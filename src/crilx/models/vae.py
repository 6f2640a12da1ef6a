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

import time
from collections.abc import Sequence

import numpy as np
import torch
from torch import nn
from tqdm.auto import tqdm

from crilx.models.convert import frames_to_device, to_numpy, uint8_to_float
from crilx.models.dcgan import DCGANDecoder, DCGANEncoder, dcgan_initialised, make_generator, num_bytes, one_hot, seeded
from crilx.models.registry import GENERATORS, LogFn
from crilx.train.guard import DivergenceGuard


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


@GENERATORS.register("vae")
class ConditionalVAE:
    """The frame-generator role (see `crilx.models.registry.FrameGenerator`) filled by a conditional VAE."""

    def __init__(
        self,
        num_tasks: int,
        device: torch.device | str,
        seed: int,
        z_dim: int = 64,
        base_channels: int = 64,
        sigma: float = 0.1,
        beta: float = 1.0,
        prior_momentum: float = 0.05,
        lr: float = 1e-3,
        betas: Sequence[float] = (0.9, 0.999),
        sample_batch: int = 256,
        snapshot_every: int = 100,
        log_every: int = 50,
    ) -> None:
        self.num_tasks = num_tasks
        self.device = torch.device(device)
        self.z_dim = z_dim
        self.recon_weight = 1.0 / (2.0 * sigma**2)
        self.beta = beta
        self.prior_momentum = prior_momentum
        self.sample_batch = sample_batch
        self.log_every = log_every
        self.net = seeded(seed, lambda: dcgan_initialised(ConditionalVAENet(z_dim, num_tasks, base_channels))).to(
            self.device
        )
        self.opt = torch.optim.Adam(self.net.parameters(), lr=lr, betas=(float(betas[0]), float(betas[1])))
        self.rng = make_generator(self.device, seed)
        self.sample_rng = make_generator(self.device, seed + 1)
        self.guard = DivergenceGuard("vae", [self.net], [self.opt], snapshot_every=snapshot_every)

    def fit(
        self,
        frames: np.ndarray,
        task_ids: np.ndarray,
        steps: int,
        batch_size: int,
        progress: bool = False,
        log: LogFn | None = None,
    ) -> dict:
        """`steps` updates on frames (N, 64, 64, 3) uint8 with task_ids (N,)."""
        data = frames_to_device(frames, self.device)
        tasks = torch.as_tensor(np.asarray(task_ids), dtype=torch.long, device=self.device)
        if len(data) != len(tasks) or not len(data):
            raise ValueError("need as many task ids as frames, and at least one frame")
        self.net.train()
        self.guard.snapshot()
        start = time.perf_counter()
        last: dict[str, torch.Tensor] = {}
        for step in tqdm(range(steps), disable=not progress, desc="vae", leave=False):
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
            if not self.guard.check(loss, step):
                continue
            self.opt.zero_grad(set_to_none=True)
            loss.backward()
            self.opt.step()
            self.guard.step_done(step)
            last = {"loss": loss.detach(), "recon_mse": sse.detach() / x[0].numel(), "kl": kl.detach()}
            if log is not None and (step + 1) % self.log_every == 0:
                log({"step": step + 1, **{k: float(v) for k, v in last.items()}})
        seconds = time.perf_counter() - start
        return {
            **{k: float(v) for k, v in last.items()},
            "steps": steps,
            "seconds": seconds,
            "samples_per_s": steps * batch_size / max(seconds, 1e-9),
            "recoveries": len(self.guard.recoveries),
        }

    def sample(self, n: int, task_id: int) -> np.ndarray:
        """(n, 64, 64, 3) uint8: decoder means of draws from task `task_id`'s prior, `sample_batch` at a time."""
        if not 0 <= task_id < self.num_tasks:
            raise ValueError(f"task_id {task_id} outside 0..{self.num_tasks - 1}")
        self.net.eval()
        out = []
        with torch.inference_mode():
            for i in range(0, n, self.sample_batch):
                b = min(self.sample_batch, n - i)
                task = torch.full((b,), task_id, dtype=torch.long, device=self.device)
                noise = torch.randn(b, self.z_dim, generator=self.sample_rng, device=self.device)
                z = self.net.prior_mean[task] + noise
                out.append(to_numpy(self.net.decode(z, task)))
        return np.concatenate(out) if out else np.zeros((0, 64, 64, 3), np.uint8)

    def state_dict(self) -> dict:
        return {
            "net": self.net.state_dict(),
            "opt": self.opt.state_dict(),
            "rng": self.rng.get_state(),
            "sample_rng": self.sample_rng.get_state(),
        }

    def load_state_dict(self, state: dict) -> None:
        self.net.load_state_dict(state["net"])
        self.opt.load_state_dict(state["opt"])
        self.rng.set_state(state["rng"])
        self.sample_rng.set_state(state["sample_rng"])
        self.guard.snapshot()

    def memory_bytes(self) -> int:
        """Encoder and decoder (the encoder is kept to go on training after a task)."""
        return num_bytes(self.net)
