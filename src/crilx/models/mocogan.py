"""MoCoGAN, the trajectory-DGR baseline's generator: task-conditioned videos of whole demonstrations.

Choices, and why:

- Loss: WGAN-GP (lambda 10, n_critic critic updates per generator update) on both critics,
  rather than MoCoGAN's original GAN loss, so that the baseline shares the loss, learning rate and
  penalty of the first-frame WGAN-GP that CRIL uses; the methods then differ in what they
  generate, not in how their GANs are trained. The generator loss is the sum of the image and
  video critics' scores, as MoCoGAN sums its two adversarial terms.
- Task conditioning: the task one-hot enters the frame generator and the motion GRU at every
  step, and both critics score "real for this task" through a projection head (see
  `mocogan_nets`). Generated trajectories therefore belong to the task they were asked for,
  with no sorting step.
- Variable lengths (23 to 124 frames): the video critic trains on contiguous clips of
  `clip_len` frames (16, as in MoCoGAN) starting at a uniformly random frame of a uniformly
  random demonstration; one GRU step is one decision step (no time subsampling), so a trajectory
  of any requested length is drawn by unrolling the GRU that many steps and has the real
  per-step dynamics the policy will label. A demonstration shorter than a clip is padded by
  repeating its last frame (the scene at rest after the stop action). The image critic sees one
  frame drawn uniformly from anywhere in the same demonstration, so whole trajectories, not only
  their first 16 steps, shape every frame. Lengths to generate are the caller's to choose.
- `clip_span="whole"` (not MoCoGAN's): the video critic sees each demonstration whole, `clip_len` frames
  evenly spaced from its first to its last, so one GRU step is 1/(clip_len - 1) of a demonstration
  whatever its length; a trajectory of L frames is rendered at L evenly spaced points of the clip, the
  latents interpolated between the two nearest steps. Why: 16 contiguous frames of a 40- to 80-move
  demonstration show a few pixels of motion, and a GRU trained on them for 40 generator updates
  draws the arm standing still for 57 steps (`experiments/replay/README.md`, section 25).
  `task_bias_phases` gives such a generator a bias video (`mocogan_nets.TaskBiasVideo`): the
  task's mean frame at each of the clip's phases, the motion from the first step.
- Budget, the framework's one rule for generators: one `fit` step is one critic update (both
  critics), the generator is updated after every `n_critic`-th step, counted across calls, and
  `batch_size` counts the real frames a step scores: max(1, batch_size // clip_len) clips, whose
  frames are also the image critic's batch. 32 frames at clip 16 is 2 clips, so `steps` and
  `batch_size` compare directly with the first-frame WGAN-GP's critic steps and batch.
- Optimiser and sampling as the WGAN-GP: Adam betas (0, 0.9), and samples come from an
  exponential moving average of the generator (decay warmed up over generator steps, batch-norm
  statistics re-estimated after each fit), so no checkpoint has to be picked by hand.
- Memory, as for every generator: what is kept between tasks to go on training, i.e. the
  generator, its EMA copy and both critics.
"""

from __future__ import annotations

import copy
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass

import numpy as np
import torch
from torch import nn

from crilx.frames import float_to_uint8, frames_to_device, uint8_to_float
from crilx.models.dcgan import num_bytes, seed_task_bias
from crilx.models.mocogan_nets import MIN_CLIP_LEN, ImageCritic, TaskBiasVideo, VideoCritic, VideoGenerator
from crilx.models.registry import TRAJECTORY_GENERATORS
from crilx.train.fit_loop import FitLoop
from crilx.train.guard import DivergenceGuard
from crilx.trajectories import Trajectories


@dataclass(frozen=True)
class MoCoGANConfig:
    """Hyperparameters; defaults follow MoCoGAN (codes, clip length) and the paper's WGAN-GP (lr, lambda)."""

    clip_len: int = 16
    """frames per clip the video critic sees (at least 13: its 3D convolutions take 12)"""
    dim_content: int = 50
    """content code, drawn once per trajectory"""
    dim_motion: int = 10
    """motion code per step (GRU hidden size, and its per-step noise size)"""
    gen_base: int = 64
    """frame generator width: 8x this at 4x4, halving to this at 32x32"""
    critic_base: int = 64
    """width of the image critic: this at 32x32, doubling to 8x at 4x4"""
    video_critic_base: int | None = None
    """width of the video critic (default: critic_base); its 3D gradient penalty dominates a step's cost"""
    lr: float = 2e-4
    betas: tuple[float, float] = (0.0, 0.9)
    gp_lambda: float = 10.0
    n_critic: int = 5
    ema_decay: float = 0.999
    """decay of the sampling copy of the generator; 0 samples from the live generator"""
    task_bias: bool = False
    """a per-task output-bias image set from the task's mean real frame (`crilx.models.dcgan.TaskBias`)"""
    task_bias_modes: int = 1
    """with task_bias: K bias images a task, the means of K groups of its real frames; a clip's content code picks one"""
    clip_span: str = "contiguous"
    """a key of CLIP_SPANS: what a real clip is, `clip_len` consecutive frames (MoCoGAN's) or the whole demonstration"""
    task_bias_phases: bool | None = None
    """the task bias as a video of clip_len phase images (`TaskBiasVideo`); None: wherever there is a task bias and
    the clips are whole (phases of contiguous clips mean nothing)"""
    log_every: int = 100
    """steps between calls of `fit`'s `log`"""
    render_chunk: int = 512
    """frames rendered per generator forward when sampling (bounds memory for long trajectories)"""
    snapshot_every: int = 100
    """good updates (critic or generator) between the divergence guard's snapshots"""
    max_retries: int = 3
    """rollbacks (each halving the learning rates) before training gives up"""

    def __post_init__(self) -> None:
        object.__setattr__(self, "betas", tuple(float(b) for b in self.betas))
        if self.clip_len < MIN_CLIP_LEN:
            raise ValueError(f"clip_len must be at least {MIN_CLIP_LEN}, got {self.clip_len}")
        if self.n_critic < 1 or self.log_every < 1 or self.render_chunk < 1:
            raise ValueError("n_critic, log_every and render_chunk must be positive")
        if self.clip_span not in CLIP_SPANS:
            raise ValueError(f"clip_span={self.clip_span!r} is unknown; allowed: {', '.join(CLIP_SPANS)}")
        if self.task_bias_phases is None:
            object.__setattr__(self, "task_bias_phases", bool(self.task_bias and self.clip_span == "whole"))
        if self.task_bias_phases and not (self.task_bias and self.clip_span == "whole"):
            raise ValueError("task_bias_phases=true needs task_bias=true and clip_span='whole' (phases of whole "
                             "demonstrations)")


# what a real clip is: `clip_len` consecutive frames from a random start (MoCoGAN's), or the whole demonstration at
# `clip_len` evenly spaced frames (`EpisodeBank.clip_index`)
CLIP_SPANS = ("contiguous", "whole")


class EpisodeBank:
    """Demonstrations resident on the device as one uint8 tensor, with clips and frames gathered by index.

    All randomness comes from the caller's generator and all indexing happens on the device, so
    feeding a batch costs a few kernel launches whatever the batch size.
    """

    def __init__(self, trajs: Trajectories, device: torch.device) -> None:
        self.frames = frames_to_device(trajs.frames, device)  # (N, 64, 64, 3) uint8
        self.starts = torch.as_tensor(trajs.episode_starts, device=device)  # (E,)
        self.lengths = torch.as_tensor(trajs.lengths, device=device)  # (E,)
        self.task = torch.as_tensor(trajs.task, device=device)  # (E,)
        self.device = device

    @property
    def num_episodes(self) -> int:
        return int(self.starts.shape[0])

    def episodes(self, n: int, rng: torch.Generator) -> torch.Tensor:
        """(n,) episode indices, uniform over episodes (the caller balances tasks by episode counts)."""
        return torch.randint(self.num_episodes, (n,), device=self.device, generator=rng)

    def clips(self, ep: torch.Tensor, length: int, rng: torch.Generator, span: str = "contiguous") -> torch.Tensor:
        """ep (B,) -> (B, 3, length, 64, 64) float in [-1, 1]: with span "contiguous", clips from a random start,
        past-the-end frames repeating the episode's last frame; with "whole", each episode at `length` evenly spaced
        frames from its first to its last."""
        frames = uint8_to_float(self.frames[self.clip_index(ep, length, rng, span)])  # (B*length, 3, 64, 64)
        return frames.view(ep.shape[0], length, 3, 64, 64).transpose(1, 2)

    def clip_index(self, ep: torch.Tensor, length: int, rng: torch.Generator | None, span: str) -> torch.Tensor:
        """(B * length,) indices into `frames` of the clips `clips` reads (rng unused for "whole")."""
        lengths = self.lengths[ep]
        steps = torch.arange(length, device=self.device)
        if span == "whole":
            offset = torch.round(steps[None, :] * (lengths[:, None] - 1) / max(1, length - 1)).long()
        else:
            span_len = (lengths - length + 1).clamp(min=1)
            start = (torch.rand(ep.shape[0], device=self.device, generator=rng) * span_len).long()
            offset = torch.minimum(start[:, None] + steps, lengths[:, None] - 1)
        return (self.starts[ep][:, None] + offset).reshape(-1)

    def frames_at(self, ep: torch.Tensor, rng: torch.Generator) -> torch.Tensor:
        """ep (B,) -> (B, 3, 64, 64) float in [-1, 1]: one frame from anywhere in each episode."""
        offset = (torch.rand(ep.shape[0], device=self.device, generator=rng) * self.lengths[ep]).long()
        return uint8_to_float(self.frames[self.starts[ep] + offset])


@TRAJECTORY_GENERATORS.register("mocogan")
class MoCoGAN:
    """Task-conditioned video generator of whole trajectories (content code + GRU motion codes).

    Built as `TRAJECTORY_GENERATORS.build("mocogan", num_tasks=..., device=..., seed=..., **hyperparams)`, with
    hyperparams the fields of `MoCoGANConfig`. `fit` continues training on every call, so a replay
    strategy calls it after each task on the new task's demonstrations mixed with generated ones.
    """

    def __init__(self, num_tasks: int, device: torch.device | str = "cpu", seed: int = 0, **hyperparams) -> None:
        if num_tasks < 1:
            raise ValueError("num_tasks must be positive")
        self.cfg = MoCoGANConfig(**hyperparams)
        self.num_tasks = num_tasks
        self.device = torch.device(device)
        cfg = self.cfg
        with torch.random.fork_rng(devices=[]):  # the same weights whatever the device, global RNG untouched
            torch.manual_seed(seed)
            self.generator = VideoGenerator(num_tasks, cfg.dim_content, cfg.dim_motion, cfg.gen_base, cfg.task_bias,
                                            cfg.task_bias_modes, cfg.clip_len if cfg.task_bias_phases else 0)
            self.image_critic = ImageCritic(num_tasks, cfg.critic_base)
            self.video_critic = VideoCritic(num_tasks, cfg.video_critic_base or cfg.critic_base)
        for m in self._modules():
            m.to(self.device)
        self.generator_ema = copy.deepcopy(self.generator).requires_grad_(False).eval()
        self._generator_steps = 0
        self.opt_g = torch.optim.Adam(self.generator.parameters(), lr=cfg.lr, betas=cfg.betas)
        critic_params = [*self.image_critic.parameters(), *self.video_critic.parameters()]
        self.opt_d = torch.optim.Adam(critic_params, lr=cfg.lr, betas=cfg.betas)
        train_seed, sample_seed = np.random.SeedSequence(seed).generate_state(2)
        self._train_rng = torch.Generator(device=self.device).manual_seed(int(train_seed))
        self._sample_rng = torch.Generator(device=self.device).manual_seed(int(sample_seed))
        self._step = 0  # critic updates so far, across fit calls
        self.guard = DivergenceGuard(
            "mocogan",
            [*self._modules(), self.generator_ema],
            [self.opt_g, self.opt_d],
            snapshot_every=cfg.snapshot_every,
            max_retries=cfg.max_retries,
        )
        self.loop = FitLoop(self.guard, cfg.log_every, reduce="mean", rate_key="clips_per_s", count="update")

    # -- training ---------------------------------------------------------------
    def fit(self, trajs: Trajectories, steps: int, batch_size: int, progress: bool = False,
            log: Callable[[dict], None] | None = None) -> dict:
        """Train `steps` critic updates (and every `n_critic`-th, a generator update) on `trajs`.

        Returns the means over this call of the losses (`loss_critic`, `loss_generator`), the
        critics' Wasserstein estimates and penalties, plus `clips_per_s` (real clips consumed by
        critic updates per second of wall time, generator updates included) and `recoveries`
        (the divergence guard's rollbacks so far: one guard serves every fit, as for the other models).
        """
        if trajs.num_episodes == 0:
            raise ValueError("fit needs at least one episode")
        if trajs.task.min() < 0 or trajs.task.max() >= self.num_tasks:
            raise ValueError(f"task ids must lie in [0, {self.num_tasks}), got {np.unique(trajs.task).tolist()}")
        bank = EpisodeBank(trajs, self.device)
        self._seed_bias(bank, trajs)
        for m in self._modules():
            m.train()
        before = self._generator_steps
        out = self.loop.run(
            lambda step: self._train_step(bank, batch_size), steps, self._clips(batch_size), progress=progress, log=log,
            finish=lambda: self._recalibrate_ema(bank, batch_size), first_step=self._step,
        )
        out["samples"] = out["updates"] * self._clips(batch_size) * self.cfg.clip_len  # real frames scored
        out["generator_updates"] = self._generator_steps - before
        return out

    def _seed_bias(self, bank: EpisodeBank, trajs: Trajectories) -> None:
        """Set the task bias of each task seen for the first time, from its real frames (a video of its episodes'
        phases with `task_bias_phases`); a task set before keeps its trained bias."""
        live, ema = self.generator.task_bias, self.generator_ema.task_bias
        if isinstance(live, TaskBiasVideo):
            ep = torch.arange(bank.num_episodes, device=self.device)
            videos = bank.frames[bank.clip_index(ep, self.cfg.clip_len, None, "whole")]
            ema.copy_tasks(live, live.set_from_videos(videos.unflatten(0, (len(ep), -1)), bank.task))
        else:
            seed_task_bias(self.generator, self.generator_ema, bank.frames,
                           torch.as_tensor(trajs.frame_task(), device=self.device))

    def _train_step(self, bank: EpisodeBank, batch: int) -> dict[str, float]:
        """A critic update and, every `n_critic`-th step (rolled back or not), a generator update."""
        metrics = self._critic_step(bank, batch)
        self._step += 1
        if self._step % self.cfg.n_critic == 0:
            metrics.update(self._generator_step(bank, batch))
        return metrics

    def _clips(self, batch: int) -> int:
        """Clips per step: `batch` counts frames, so a step scores as many real frames as a frame GAN's."""
        return max(1, batch // self.cfg.clip_len)

    def _critic_step(self, bank: EpisodeBank, batch: int) -> dict[str, float]:
        rng, t = self._train_rng, self.cfg.clip_len
        ep = bank.episodes(self._clips(batch), rng)
        task = bank.task[ep]
        real_clips = bank.clips(ep, t, rng, self.cfg.clip_span)
        with torch.no_grad():
            fake_clips = self.generator.clips(task, t, rng)
        real_frames, fake_frames, frame_task = _frames_of(real_clips), _frames_of(fake_clips), task.repeat_interleave(t)
        w_img, gp_img = self._critic_terms(self.image_critic, real_frames, fake_frames, frame_task)
        w_vid, gp_vid = self._critic_terms(self.video_critic, real_clips, fake_clips, task)
        loss = -(w_img + w_vid) + self.cfg.gp_lambda * (gp_img + gp_vid)
        if not self.loop.update(loss, self.opt_d, self._step):
            return {}
        self.loop.done(self._step)
        parts = {
            "loss_critic": loss,
            "wdist_image": w_img,
            "wdist_video": w_vid,
            "gp_image": gp_img,
            "gp_video": gp_vid,
        }
        return {k: float(v.detach()) for k, v in parts.items()}

    def _generator_step(self, bank: EpisodeBank, batch: int) -> dict[str, float]:
        rng = self._train_rng
        task = bank.task[bank.episodes(self._clips(batch), rng)]
        critics = [self.image_critic, self.video_critic]
        _requires_grad(critics, False)  # no critic gradients wasted on the generator's update
        try:
            fake_clips = self.generator.clips(task, self.cfg.clip_len, rng)
            frame_task = task.repeat_interleave(self.cfg.clip_len)
            loss = -(self.image_critic(_frames_of(fake_clips), frame_task).mean()
                     + self.video_critic(fake_clips, task).mean())
            if not self.loop.update(loss, self.opt_g, self._step):
                return {}
        finally:
            _requires_grad(critics, True)
        self._update_ema()
        self.loop.done(self._step)
        return {"loss_generator": float(loss.detach())}

    @torch.no_grad()  # the average is not part of any graph: without this every update would extend one
    def _update_ema(self) -> None:
        self._generator_steps += 1
        k = self._generator_steps
        decay = min(self.cfg.ema_decay, (1 + k) / (10 + k))
        ema, live = list(self.generator_ema.parameters()), list(self.generator.parameters())
        torch._foreach_lerp_(ema, live, 1.0 - decay)

    @torch.no_grad()
    def _recalibrate_ema(self, bank: EpisodeBank, batch: int, passes: int = 8) -> None:
        """Re-estimate the EMA generator's batch-norm statistics under its own averaged weights."""
        bns = [m for m in self.generator_ema.modules() if isinstance(m, nn.modules.batchnorm._BatchNorm)]
        for m in bns:
            m.reset_running_stats()
            m.momentum = None  # a plain average over the passes
        self.generator_ema.train()
        for _ in range(passes):
            task = bank.task[bank.episodes(self._clips(batch), self._train_rng)]
            self.generator_ema.clips(task, self.cfg.clip_len, self._train_rng)
        for m in bns:
            m.momentum = 0.1  # as built: a fit loaded from the fit cache leaves the same module (only these passes use it)
        self.generator_ema.eval()

    def _critic_terms(
        self, critic: nn.Module, real: torch.Tensor, fake: torch.Tensor, task: torch.Tensor
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """Wasserstein estimate E[D(real)] - E[D(fake)] and the gradient penalty on interpolates.

        real, fake: (B, ...) with the same task labels (B,), so each interpolate has one task.
        """
        b = real.shape[0]
        scores = critic(torch.cat([real, fake]), task.repeat(2))
        wdist = scores[:b].mean() - scores[b:].mean()
        alpha = torch.rand(b, *([1] * (real.dim() - 1)), device=self.device, generator=self._train_rng)
        mix = (real + alpha * (fake - real)).requires_grad_(True)
        (grad,) = torch.autograd.grad(critic(mix, task).sum(), mix, create_graph=True)
        gp = ((grad.flatten(1).norm(dim=1) - 1.0) ** 2).mean()
        return wdist, gp

    # -- sampling ---------------------------------------------------------------
    @torch.inference_mode()
    def sample_trajectories(self, n: int, task_id: int, lengths: np.ndarray | Sequence[int]) -> list[np.ndarray]:
        """n trajectories of task `task_id`; the i-th is (lengths[i], 64, 64, 3) uint8.

        All n are unrolled together for the longest length and only the requested steps are rendered.
        """
        lengths = np.asarray(lengths, np.int64).reshape(-1)
        if len(lengths) != n:
            raise ValueError(f"need one length per trajectory: n={n}, got {len(lengths)} lengths")
        if n and lengths.min() < 1:
            raise ValueError("every length must be at least 1")
        if not 0 <= task_id < self.num_tasks:
            raise ValueError(f"task_id must lie in [0, {self.num_tasks}), got {task_id}")
        if n == 0:
            return []
        gen = self.generator_ema if self.cfg.ema_decay > 0 else self.generator
        was_training = gen.training
        gen.eval()
        try:
            task = torch.full((n,), task_id, dtype=torch.long, device=self.device)
            if self.cfg.clip_span == "whole":
                z, phase = _spread(gen.latents(task, self.cfg.clip_len, self._sample_rng), lengths)
            else:
                z = gen.latents(task, int(lengths.max()), self._sample_rng)  # (n, L, D)
                steps = torch.arange(z.shape[1], device=self.device)
                wanted = steps[None, :] < torch.as_tensor(lengths, device=self.device)[:, None]
                z, phase = z[wanted], steps.expand(n, -1)[wanted].to(z.dtype)  # (sum(lengths), D), trajectory by trajectory
            chunk = self.cfg.render_chunk
            frames = [float_to_uint8(gen.render(c, p)) for c, p in zip(z.split(chunk), phase.split(chunk), strict=True)]
            flat = torch.cat(frames).cpu().numpy()
        finally:
            gen.train(was_training)
        return [np.ascontiguousarray(a) for a in np.split(flat, np.cumsum(lengths)[:-1])]

    def sample(self, n: int, task_id: int) -> np.ndarray:
        """(n, 64, 64, 3) uint8 first frames of task `task_id`, for diagnostics."""
        trajs = self.sample_trajectories(n, task_id, np.ones(n, np.int64))
        return np.concatenate(trajs) if trajs else np.zeros((0, 64, 64, 3), np.uint8)

    # -- state ------------------------------------------------------------------
    def state_dict(self) -> dict:
        """Everything needed to resume exactly: weights, optimiser moments, both RNG streams, the step count.

        A deep copy, so later training does not change a state already taken.
        """
        return copy.deepcopy(
            {
                "config": asdict(self.cfg),
                "num_tasks": self.num_tasks,
                "generator": self.generator.state_dict(),
                "generator_ema": self.generator_ema.state_dict(),
                "generator_steps": self._generator_steps,
                "image_critic": self.image_critic.state_dict(),
                "video_critic": self.video_critic.state_dict(),
                "opt_g": self.opt_g.state_dict(),
                "opt_d": self.opt_d.state_dict(),
                "train_rng": self._train_rng.get_state(),
                "sample_rng": self._sample_rng.get_state(),
                "step": self._step,
            }
        )

    def load_state_dict(self, state: dict) -> None:
        config = MoCoGANConfig(**state["config"])
        if config != self.cfg or state["num_tasks"] != self.num_tasks:
            raise ValueError("state was saved by a MoCoGAN with other hyperparameters or task count")
        self.generator.load_state_dict(state["generator"])
        self.generator_ema.load_state_dict(state["generator_ema"])
        self._generator_steps = int(state["generator_steps"])
        self.image_critic.load_state_dict(state["image_critic"])
        self.video_critic.load_state_dict(state["video_critic"])
        self.opt_g.load_state_dict(state["opt_g"])
        self.opt_d.load_state_dict(state["opt_d"])
        self._train_rng.set_state(state["train_rng"].cpu())
        self._sample_rng.set_state(state["sample_rng"].cpu())
        self._step = int(state["step"])
        self.guard.snapshot()

    def memory_bytes(self) -> int:
        """Bytes kept between tasks, by the rule every generator follows: the generator, its EMA copy and the
        critics (training continues warm on the next task); optimiser moments are not counted."""
        return num_bytes(self.generator, self.generator_ema, self.image_critic, self.video_critic)

    def _modules(self) -> list[nn.Module]:
        return [self.generator, self.image_critic, self.video_critic]


@TRAJECTORY_GENERATORS.register("mocogan_whole")
class MoCoGANWhole(MoCoGAN):
    """MoCoGAN whose clips are whole demonstrations (`clip_span="whole"`), with a bias video wherever it has a task
    bias: the module docstring's variant, under a name of its own (`generator=mocogan` with
    `budget.video_span=whole` is the same)."""

    def __init__(self, num_tasks: int, device: torch.device | str = "cpu", seed: int = 0, **hyperparams) -> None:
        hyperparams.setdefault("clip_span", "whole")
        super().__init__(num_tasks, device, seed, **hyperparams)


def _spread(z: torch.Tensor, lengths: np.ndarray) -> tuple[torch.Tensor, torch.Tensor]:
    """z (n, T, D) whole-demonstration latents -> the latents of each trajectory's lengths[i] frames, at evenly
    spaced phases from step 0 to T - 1 and linear between the two nearest steps, (sum(lengths), D), with those
    phases (sum(lengths),)."""
    t = z.shape[1]
    traj = torch.as_tensor(np.repeat(np.arange(len(lengths)), lengths), device=z.device)
    phase = torch.cat([torch.linspace(0, t - 1, int(n), device=z.device, dtype=z.dtype) if n > 1
                       else torch.zeros(1, device=z.device, dtype=z.dtype) for n in lengths])
    lo = phase.floor().long().clamp_(0, t - 1)
    hi = (lo + 1).clamp_(max=t - 1)
    frac = (phase - lo)[:, None]
    a, b = z[traj, lo], z[traj, hi]
    return a + frac * (b - a), phase


def _frames_of(clips: torch.Tensor) -> torch.Tensor:
    """(B, 3, T, 64, 64) -> (B*T, 3, 64, 64), clip by clip: the image critic's batch."""
    b, c, t, h, w = clips.shape
    return clips.transpose(1, 2).reshape(b * t, c, h, w)


def _requires_grad(modules: list[nn.Module], flag: bool) -> None:
    for m in modules:
        for p in m.parameters():
            p.requires_grad_(flag)
