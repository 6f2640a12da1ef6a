"""The paper's action-conditioned encoder-decoder next-frame predictor (CRIL's transition model).

A conv encoder maps the frame to a 64-d code; an MLP embeds [one-hot task,
one-hot action] to 64-d; the two are concatenated and a DCGAN-shaped decoder
maps them back to 64x64. Trained with MSE, Adam lr 2e-4.

One departure, on by default (`residual=True`): the decoder predicts a change
that is added to the input frame (then clipped to [-1, 1]) rather than the whole
next frame. Most of a frame does not move between steps, and what does not move
includes the small task detail (the reach goal, one or two pixels) that a 64-d
bottleneck would otherwise blur away; since rolled-out frames are fed back as
inputs, a blurred goal would be lost for the rest of the trajectory. At
initialisation the change is near zero, so the untrained predictor copies its
input, the honest baseline.

Another, off by default (`input_noise`): Gaussian noise on the input frames in training, the target
left clean. In a rollout the predictor's own small errors are fed back as inputs and pile up into
noise within 20 steps; trained on noisy inputs, each step also removes some of it.

A third, off by default (`rollout_steps` K): training on runs of K chained transitions of one episode,
each prediction fed back as the next input and the loss averaged over the K predicted frames, so that the
loss sees the error that compounds in a rollout, not only the one-step error.

A fourth, off by default (`anchor`): the first frame of the episode is an input beside the current one, and
the decoder also draws a mask that blends the first frame back in where nothing has moved: next = (1 - m) *
(current + change) + m * first. In the scene only the arm and the object move; the table, the walls and the goal
marker are where the first frame shows them for the whole episode. A residual predictor keeps them only as long
as its changes there stay zero, and in a rollout its small errors there are fed back and pile up: the reach
replay lost the goal marker within about 30 imagined frames (`experiments/replay/README.md`). With the mask the
static part of every imagined frame can be the first frame's own pixels however long the rollout, the idea of
the background masks of Finn et al. (2016)'s video predictors. The mask starts at one half: where nothing has
learned to move, an input's drift halves with every step, and a rollout from the first frame starts as its copy.
Where the arm moves it must learn m = 0. On teacher-forced inputs, which equal the first frame wherever nothing
moved, the mask has little to learn from; with `input_noise` the input is wrong and the first frame right on
every still pixel, and it learns to take the first frame there. Measured (`experiments/replay/README.md`, section
11): with noise 0.1 it keeps about half of reach's marker through 40 imagined moves where the plain U-Net keeps
none, and cril's success does not rise with it.

A fifth, off by default (`motion_weight` w): the squared error of every pixel that moves between the real input
frame and its target (by more than `MOVED` in some channel) counts 1 + w times, the loss a weighted mean. In the
scene only the arm moves, about 110 of 4,096 pixels a move (`experiments/replay/probes/arm_motion.py`), so under a
plain mean the error of a misplaced arm is a small share of the loss. At the quick budget the imagined arm does
not follow the real one under the same moves (10-19 moves in, its centroid has travelled 1.5-9.6 px where the real
one travelled 0.9, five seeds), and the policy that labels the replay, which reads the arm's place to choose its
move, picks another move on 0.09-0.80 of those imagined frames than on their real twins
(`experiments/replay/probes/label_agreement.py`, `experiments/replay/README.md` section 12).

A sixth, off by default (`from_first`): every frame is drawn from the episode's first frame and the net move since
it (the sum of the executed moves, one unit per move along x, y and z), never from the previous prediction. A
discrete move shifts the gripper's target by a fixed step, so where the arm is follows from the net move; a
predictor fed its own frames carries each frame's small misplacement of the arm into the next, and after 20-40
moves the imagined arm is 1-6 px from the real one, where reach's last legs are decided against a 2-3 px goal
(`experiments/replay/README.md`, section 12). Drawn from the first frame, a frame's error does not reach the next
one. What the net move does not say (a drawer left open when the arm has come back) the first frame cannot show;
on the quick tasks the arm's path makes it nearly so. The current frame is not read, so `input_noise` and
`anchor` do not apply.

A seventh, off by default (`weight_average` d): an exponential moving average of the weights through each fit
(each update moves it 1 - d of the way to the new weights), and the fit ends with the net set to it, as the
policy trainer's `train.weight_average` does. The replay is imagined from the weights the last fit ended on,
and at the quick budget how the predictor trains moves cril's reach a lot: a larger step (lr 5e-4 for 2e-4)
halved it right after the second stage on both seeds tried (`experiments/replay/README.md`, section 17).
Measured there at 0.99 on two seeds: imagined frames far closer to the real ones by KID, cril's reach not better;
off in every preset.

An eighth, off by default (`net_move`): the net move since the first frame (as `from_first` reads it) joins the
task and the move in the conditioning, and the current frame is read as always. A fed-back predictor knows where
the arm is only from its own last frame, whose misplacement it carries on; `from_first` knows it from the net
move but not from the frame, and lost the imagined arm's response to the moves (`experiments/replay/README.md`,
section 12). With both, what the frame shows and where the moves put the arm are read side by side. Measured once,
by `experiments/replay/probes/plan_success.py` on seed 0's run refitted with it: 8 of 30 imagined reach plans
succeed in the simulator, as with the run's own predictor (8) and a refit of the same config (6): not adopted.

A ninth, off by default (`gdl_weight` g): the image-gradient difference loss of Mathieu et al. (2016) is added,
g times, to the squared error: the squared difference between the absolute horizontal (and vertical) neighbour
differences of the prediction and of the target. Under a squared error alone an uncertain edge is drawn as the
mean of where it might be, a blur; the imagined arm's outline and the goal marker fade within some 20 fed-back
frames, and the policy that labels the replay reads its moves off that outline. The gradient term is lowest
where the prediction's edges are as sharp as the target's and in the same place.

A tenth, off by default (`anchor_mask_weight` w, with `anchor`): the anchor's mask is taught, w times a binary
cross-entropy beside the squared error, to be one where the target frame is its episode's first frame (every
channel the same stored value) and zero elsewhere. Left to the squared error alone the mask is free wherever a blend and
the predicted change draw the same pixels, and on reach one seed's anchored predictor blended the first frame's low,
small gripper over the rising one: its imagined arm shrank through the 18-move rise where the real one grows, and
none of its imagined plans ended the rise (`experiments/replay/README.md`, section 23). Taught, the mask keeps the
still scene (the goal marker with it) and leaves every pixel the arm has changed to the predicted change. Measured
(section 24): the predicted change then draws reach's rising gripper changed at once, more than the
rise has changed it, so the imagined plans end the rise early; no weight gave more plans that succeed than the
preset's predictor.

Registered beside it, `unet`: the same encoder and decoder with skip connections (U-Net), each decoder level
also reading the encoder's features at its resolution. Through the 64-d code alone the decoder must redraw the
arm's outline from a summary of the whole frame, and at a move's shift of a third of a pixel the arm smears
and fades within 20 predicted steps (`experiments/replay/README.md`, section 8); with the skips the outline is
at hand at every scale and the code has only to say where it moves. The same net is `encdec` with `skips=True`,
so that a preset can give the paper's predictor its skips (`budget.predictor_skips`) without a method file
naming another predictor.

Weights start from PyTorch's default initialisation, not DCGAN's N(0, 0.02): that
one is tuned for adversarial training, and a regression from so small weights
learns several times slower here.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import partial

import numpy as np
import torch
from torch import nn

from crilx.frames import frames_to_device, to_tensor, uint8_to_float
from crilx.models.dcgan import DCGANDecoder, DCGANEncoder, make_generator, num_bytes, one_hot, seeded
from crilx.models.registry import PREDICTORS, LogFn
from crilx.sim.actions import MOVES
from crilx.train.fit_loop import FitLoop
from crilx.train.guard import DivergenceGuard
from crilx.train.state import Checkpointed
from crilx.train.weight_average import WeightAverage
from crilx.trajectories import Trajectories

MOVE_SCALE = 16.0  # net moves enter the embedding divided by this: a quick episode's legs are 10-25 moves
MOVED = 0.1  # on [-1, 1] pixels, about 13 of 255: above the renderer's noise, below any edge of the arm
UNCHANGED = 1.0 / 255  # on [-1, 1] pixels, half a grey level: the same stored value (the anchor mask's target)


def motion_weighted_mse(pred: torch.Tensor, target: torch.Tensor, previous: torch.Tensor, weight: float) -> torch.Tensor:
    """Mean squared error over (B, 3, H, W) frames where each pixel whose target differs from the real previous
    frame by more than MOVED (in any channel) weighs 1 + weight; a weighted mean, so weight 0 is the plain MSE
    and the loss keeps its scale whatever the share of moving pixels."""
    se = (pred - target).pow(2)
    if weight == 0:
        return se.mean()
    moved = ((target - previous).abs().amax(1, keepdim=True) > MOVED).to(se.dtype)
    w = 1.0 + weight * moved
    return (se * w).sum() / (w.sum() * se.shape[1])


def gradient_difference(pred: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
    """Mean squared difference of the absolute neighbour differences along x and along y of (B, C, H, W) frames
    (Mathieu et al. 2016, with alpha 2): zero for a prediction whose edges are the target's."""
    dx = (pred[..., :, 1:] - pred[..., :, :-1]).abs() - (target[..., :, 1:] - target[..., :, :-1]).abs()
    dy = (pred[..., 1:, :] - pred[..., :-1, :]).abs() - (target[..., 1:, :] - target[..., :-1, :]).abs()
    return dx.pow(2).mean() + dy.pow(2).mean()


def still_mask_loss(logits: torch.Tensor, target: torch.Tensor, first: torch.Tensor) -> torch.Tensor:
    """Binary cross-entropy of an anchored predictor's mask logits (B, 1, H, W) against where the target frame is
    its episode's first frame (every channel the same stored value): the pixels the first frame may be blended back
    into. Not within `MOVED`: as reach's gripper rises about 200 of its pixels change by 1 to 12 grey levels, its
    shading (the rise's only sign in the top view), and a mask taught to copy those drew no rise at all."""
    still = ((target - first).abs() <= UNCHANGED).all(1, keepdim=True).to(logits.dtype)
    return nn.functional.binary_cross_entropy_with_logits(logits, still)


@dataclass(frozen=True)
class _Transitions:
    """A fit's data on the device: the stored frames once, and per transition (M,) the indices of its input and
    target frames (`Trajectories.transitions`), the move executed and the task."""

    frames: torch.Tensor
    src: torch.Tensor
    dst: torch.Tensor
    actions: torch.Tensor
    tasks: torch.Tensor
    first: torch.Tensor  # per transition, the index of its episode's first frame (an anchored predictor's input)
    moved: torch.Tensor  # per transition (M, 3), the net move since the first frame, this one's included


def net_moves(trajs: Trajectories) -> np.ndarray:
    """(N, 3) per frame, the net move from its episode's first frame through the move executed at that frame (the
    position the next frame shows, in moves): what a `from_first` predictor draws from."""
    step = MOVES[trajs.executed]
    total = np.cumsum(step, 0)
    before = np.repeat(total[trajs.episode_starts] - step[trajs.episode_starts], trajs.lengths, 0)
    return total - before



class EncoderDecoder(nn.Module):
    """forward: frames (B, 3, 64, 64) in [-1, 1], actions (B,), tasks (B,), and with `anchor` the episodes' first
    frames (B, 3, 64, 64) -> next frames (B, 3, 64, 64) in [-1, 1]."""

    def __init__(
        self,
        num_tasks: int,
        num_actions: int,
        base: int = 64,
        code_dim: int = 64,
        embed_dim: int = 64,
        norm: str = "batch",
        residual: bool = True,
        skips: bool = False,
        anchor: bool = False,
        from_first: bool = False,
        net_move: bool = False,
    ) -> None:
        super().__init__()
        if anchor and not residual:
            raise ValueError("the predictor's anchor blends the first frame into a change of the current one: "
                             "it needs residual=true")
        if from_first and anchor:
            raise ValueError("a from_first predictor draws from the first frame alone; anchor does not apply: "
                             "allowed: anchor=false with from_first=true")
        if from_first and net_move:
            raise ValueError("a from_first predictor already reads the net move: allowed: net_move=false with "
                             "from_first=true")
        self.num_tasks, self.num_actions, self.residual, self.skips = num_tasks, num_actions, residual, skips
        self.anchor, self.from_first, self.net_move = anchor, from_first, net_move
        conv = DCGANEncoder(6 if anchor else 3, base, norm=norm)
        self.encoder = nn.Sequential(conv, nn.Conv2d(conv.out_channels, code_dim, 4, 1, 0), nn.Flatten())
        self.embed = nn.Sequential(
            nn.Linear(num_tasks + num_actions + (3 if from_first or net_move else 0), embed_dim), nn.ReLU(True),
            nn.Linear(embed_dim, embed_dim),
        )
        self.decoder = DCGANDecoder(code_dim + embed_dim, base, out_channels=4 if anchor else 3, norm=norm,
                                    out_activation=not residual,
                                    skip_channels=conv.level_channels[::-1] if skips else None)
        if residual:  # start as the identity: a near-zero change (none with skips, whose inputs are larger)
            last = self.decoder.net[-1]
            with torch.no_grad():
                last.weight.mul_(0.0 if skips else 0.01)
                last.bias.zero_()  # with `anchor`, a zero mask logit: the mask starts at one half (module docstring)

    def forward(
        self, frames: torch.Tensor, actions: torch.Tensor, tasks: torch.Tensor, first: torch.Tensor | None = None,
        moved: torch.Tensor | None = None,
    ) -> torch.Tensor:
        return self.predict(frames, actions, tasks, first, moved)[0]

    def predict(
        self, frames: torch.Tensor, actions: torch.Tensor, tasks: torch.Tensor, first: torch.Tensor | None = None,
        moved: torch.Tensor | None = None,
    ) -> tuple[torch.Tensor, torch.Tensor | None]:
        """The next frames and, with `anchor`, the logits (B, 1, 64, 64) of the mask that blended the first frame
        in (None otherwise): an `anchor_mask_weight` fit supervises them."""
        cond = torch.cat([one_hot(tasks, self.num_tasks), one_hot(actions, self.num_actions)], 1)
        seen = frames
        if self.from_first:
            if first is None or moved is None:
                raise ValueError("a from_first predictor needs the episodes' first frames and their net moves")
            cond = torch.cat([cond, moved.to(cond.dtype) / MOVE_SCALE], 1)
            frames = seen = first
        elif self.net_move:
            if moved is None:
                raise ValueError("a net_move predictor needs the episodes' net moves")
            cond = torch.cat([cond, moved.to(cond.dtype) / MOVE_SCALE], 1)
        if self.anchor:
            if first is None:
                raise ValueError("an anchored predictor needs the episodes' first frames")
            seen = torch.cat([frames, first], 1)
        if self.skips:
            conv, to_code, flat = self.encoder
            levels = conv.levels(seen)  # 32x32 ... 4x4
            out = self.decoder(torch.cat([flat(to_code(levels[-1])), self.embed(cond)], 1), levels[::-1])
        else:
            out = self.decoder(torch.cat([self.encoder(seen), self.embed(cond)], 1))
        if self.anchor:
            mask = torch.sigmoid(out[:, 3:])
            return ((1 - mask) * (frames + out[:, :3]) + mask * first).clamp(-1.0, 1.0), out[:, 3:]
        return ((frames + out).clamp(-1.0, 1.0) if self.residual else out), None


@PREDICTORS.register("encdec")
class EncDecPredictor(Checkpointed):
    """The next-frame-predictor role (see `crilx.models.registry.NextFramePredictor`)."""

    name = "encdec"
    skips = False  # U-Net skip connections (module docstring): the `unet` option

    def __init__(
        self, num_tasks: int, device: torch.device | str, seed: int,  # what the registry passes every component
        num_actions: int = 7,  # the policy's discrete actions
        base_channels: int = 64, code_dim: int = 64, embed_dim: int = 64, norm: str = "batch", residual: bool = True,
        lr: float = 2e-4, betas: Sequence[float] = (0.9, 0.999),  # optimiser
        input_noise: float = 0.0,  # std of Gaussian noise on training inputs (module docstring)
        rollout_steps: int = 1,  # predictions chained per training sequence (module docstring)
        anchor: bool = False,  # the first frame blended back in where nothing moves (module docstring)
        anchor_mask_weight: float = 0.0,  # the anchor's mask taught where the target is the first frame (docstring)
        skips: bool | None = None,  # U-Net skip connections (module docstring); None: the class's
        motion_weight: float = 0.0,  # extra weight on the pixels that move (module docstring)
        gdl_weight: float = 0.0,  # weight of the gradient difference loss beside the squared error (module docstring)
        from_first: bool = False,  # every frame drawn from the first one and the net move (module docstring)
        net_move: bool = False,  # the net move read beside the current frame (module docstring)
        weight_average: float = 0.0,  # decay of the weights' moving average a fit ends on (module docstring)
        eval_batch: int = 256,  # open-loop rollouts
        snapshot_every: int = 100, log_every: int = 50,  # the fit loop's: guard snapshots, log records
    ) -> None:
        self.num_tasks, self.num_actions = num_tasks, num_actions
        self.device = torch.device(device)
        self.eval_batch = eval_batch
        self.input_noise = float(input_noise)
        if int(rollout_steps) < 1:
            raise ValueError(f"predictor rollout_steps must be at least 1, got {rollout_steps}")
        self.rollout_steps = int(rollout_steps)
        if not float(motion_weight) >= 0:
            raise ValueError(f"predictor motion_weight must be 0 or more, got {motion_weight}")
        self.motion_weight = float(motion_weight)
        if not float(gdl_weight) >= 0:
            raise ValueError(f"predictor gdl_weight must be 0 or more, got {gdl_weight}")
        self.gdl_weight = float(gdl_weight)
        if not float(anchor_mask_weight) >= 0:
            raise ValueError(f"predictor anchor_mask_weight must be 0 or more, got {anchor_mask_weight}")
        if float(anchor_mask_weight) and not anchor:
            raise ValueError("predictor anchor_mask_weight teaches the anchor's mask: allowed: anchor_mask_weight=0 "
                             "without anchor=true")
        self.anchor_mask_weight = float(anchor_mask_weight)
        if not 0.0 <= float(weight_average) < 1.0:
            raise ValueError(f"predictor weight_average must lie in [0, 1), got {weight_average}")
        self.weight_average = float(weight_average)
        self._average: WeightAverage | None = None
        if skips is not None and type(self).skips and not skips:
            raise ValueError(f"the {self.name} predictor always has its skip connections; skips=false is encdec")
        self.skips = bool(self.skips if skips is None else skips)
        self.net = seeded(
            seed, lambda: EncoderDecoder(num_tasks, num_actions, base_channels, code_dim, embed_dim, norm, residual, self.skips,
                                         bool(anchor), bool(from_first), bool(net_move))
        ).to(self.device)
        self.opt = torch.optim.Adam(self.net.parameters(), lr=lr, betas=(float(betas[0]), float(betas[1])))
        self._moves = torch.as_tensor(MOVES, dtype=torch.float32, device=self.device)
        self.rng = make_generator(self.device, seed)
        self.guard = DivergenceGuard(self.name, [self.net], [self.opt], snapshot_every=snapshot_every)
        self.loop = FitLoop(self.guard, log_every)

    # -- training --------------------------------------------------------------
    def fit(self, trajs: Trajectories, steps: int, batch_size: int, progress: bool = False,
            log: LogFn | None = None) -> dict:
        """`steps` updates on the consecutive-frame transitions inside the episodes of `trajs` (the move
        executed between them, the episode's task).

        The frames go to the device once, as stored; each batch gathers its inputs and targets from them by
        index. A replay of many imagined episodes would otherwise be copied twice more (every source and every
        target frame), and that copy grew with every task replayed. With `rollout_steps` K > 1 training learns
        from runs of K transitions of one episode. The summary's `mse` is on [-1, 1] pixels (the training
        loss); `copy_mse` is what copying the input would score on the same batches, for scale.
        """
        src, dst, actions = trajs.transitions()
        if not len(src):
            raise ValueError("the predictor needs at least one transition (an episode of two frames or more)")
        frames = frames_to_device(trajs.frames, self.device)
        data = _Transitions(
            frames,
            torch.as_tensor(src, dtype=torch.long, device=self.device),
            torch.as_tensor(dst, dtype=torch.long, device=self.device),
            torch.as_tensor(actions, dtype=torch.long, device=self.device),
            torch.as_tensor(trajs.frame_task()[src], dtype=torch.long, device=self.device),
            torch.as_tensor(np.repeat(trajs.episode_starts, trajs.lengths)[src], dtype=torch.long, device=self.device),
            torch.as_tensor(net_moves(trajs)[src], dtype=torch.float32, device=self.device),
        )
        starts = self._sequence_starts(np.r_[src[1:] == dst[:-1], False])
        self.net.train()
        step = partial(self._train_step, data, starts, batch_size)
        finish = None
        if self.weight_average:
            self._average = WeightAverage(self.net, self.weight_average)
            finish = self._average.apply
        summary = self.loop.run(step, steps, batch_size, progress=progress, log=log, finish=finish)
        self._average = None
        return summary

    def _sequence_starts(self, chained: np.ndarray) -> torch.Tensor | None:
        """Transitions that start a run of `rollout_steps` chained ones (None: single transitions);
        `chained` (M,) says which transitions continue into the next one (its target is the next's input)."""
        k = self.rollout_steps
        if k == 1:
            return None
        c = np.asarray(chained, bool)
        ok = np.ones(max(len(c) - k + 1, 0), bool)
        for i in range(k - 1):
            ok &= c[i : i + len(ok)]
        if not ok.any():
            raise ValueError(f"no run of {k} chained transitions to train rollout_steps={k} on")
        return torch.as_tensor(np.flatnonzero(ok), device=self.device)

    def _train_step(
        self, data: _Transitions, starts: torch.Tensor | None, batch_size: int, step: int,
    ) -> dict[str, torch.Tensor] | None:
        """One MSE update; None when the guard rolled back.

        Single transitions drawn uniformly, or (rollout_steps K > 1) batch_size // K runs of K chained
        transitions, each prediction fed back as the next input, so a step predicts as many frames either way.
        """
        k = self.rollout_steps
        if starts is None:
            idx = torch.randint(len(data.src), (batch_size,), generator=self.rng, device=self.device)
        else:
            pick = torch.randint(len(starts), (max(1, batch_size // k),), generator=self.rng, device=self.device)
            idx = starts[pick]
        x = uint8_to_float(data.frames[data.src[idx]])
        seen = x
        if self.input_noise > 0:
            seen = x + self.input_noise * torch.randn(x.shape, generator=self.rng, device=self.device)
        targets = [uint8_to_float(data.frames[data.dst[idx + i]]) for i in range(k)]
        first = uint8_to_float(data.frames[data.first[idx]]) if self.net.anchor or self.net.from_first else None
        mse = gdl = still = x.new_zeros(())
        for i, (before, y) in enumerate(zip([x, *targets], targets, strict=False)):
            seen, mask = self.net.predict(seen, data.actions[idx + i], data.tasks[idx + i], first, data.moved[idx + i])
            mse = mse + motion_weighted_mse(seen, y, before, self.motion_weight) / k
            if self.gdl_weight:
                gdl = gdl + gradient_difference(seen, y) / k
            if self.anchor_mask_weight:
                still = still + still_mask_loss(mask, y, first) / k
        loss = mse + self.gdl_weight * gdl + self.anchor_mask_weight * still
        if not self.loop.update(loss, self.opt):
            return None
        if self._average is not None:
            self._average.update()
        out = {"mse": mse.detach(), "copy_mse": (x - targets[0]).pow(2).mean()}
        if self.gdl_weight:
            out["gdl"] = gdl.detach()
        if self.anchor_mask_weight:
            out["mask_bce"] = still.detach()
        return out

    # -- use ---------------------------------------------------------------------
    def step(self, frames: torch.Tensor, actions: torch.Tensor, task_ids: torch.Tensor,
             first: torch.Tensor | None = None, moved: torch.Tensor | None = None) -> torch.Tensor:
        """frames (B, 3, 64, 64) float in [-1, 1] on the device, actions (B,), task_ids (B,), the episodes' first
        frames like `frames` (read by an anchored or from_first predictor only), and (B, 3) their net moves since
        the first frame, this action included (read by a from_first or net_move predictor only) -> (B, 3, 64, 64)."""
        self.net.eval()
        with torch.inference_mode():
            return self.net(frames.to(self.device), actions.to(self.device), task_ids.to(self.device),
                            None if first is None else first.to(self.device),
                            None if moved is None else moved.to(self.device))

    def open_loop_error(self, trajs: Trajectories, horizons: Sequence[int] = (1, 5, 20)) -> dict:
        """Roll each episode out from its first frame with its true actions, feeding predictions back.

        Errors are on images scaled to [0, 1]: `mse@h` is the mean squared error per pixel
        and channel between the prediction h steps ahead and the real frame, over episodes
        longer than h; `psnr@h` = 10 log10(1 / mse@h); `copy_mse@h` is the error of simply
        repeating the first frame (what a useless predictor scores); `episodes@h` counts the
        episodes that reach h. Horizons no episode reaches are reported with NaN errors.
        """
        horizons = sorted(int(h) for h in horizons)
        if not horizons or horizons[0] < 1:
            raise ValueError("horizons must be positive")
        sums = {h: [0.0, 0.0, 0] for h in horizons}  # squared error, copy error, episodes
        for chunk in np.array_split(np.arange(trajs.num_episodes), max(1, -(-trajs.num_episodes // self.eval_batch))):
            if len(chunk):
                self._roll_chunk(trajs, chunk, horizons, sums)
        out: dict[str, float] = {}
        for h in horizons:
            se, copy_se, n = sums[h]
            mse = se / n if n else float("nan")
            out[f"mse@{h}"] = mse
            out[f"psnr@{h}"] = float(10 * np.log10(1.0 / max(mse, 1e-12))) if n else float("nan")
            out[f"copy_mse@{h}"] = copy_se / n if n else float("nan")
            out[f"episodes@{h}"] = n
        return out

    def _roll_chunk(self, trajs: Trajectories, episodes: np.ndarray, horizons: list[int], sums: dict) -> None:
        starts, lengths = trajs.episode_starts[episodes], trajs.lengths[episodes]
        tasks = torch.as_tensor(trajs.task[episodes], dtype=torch.long, device=self.device)
        first = to_tensor(trajs.frames[starts], self.device)
        frames = first
        moved = torch.zeros((len(episodes), 3), device=self.device)
        for t in range(1, min(horizons[-1], int(lengths.max()) - 1) + 1):
            # episodes already past their end keep stepping with a clipped index; their errors are not counted
            prev = np.minimum(starts + t - 1, starts + lengths - 1)
            actions = torch.as_tensor(trajs.executed[prev], dtype=torch.long, device=self.device)
            moved = moved + self._moves[actions]
            frames = self.step(frames, actions, tasks, first, moved)
            if t in sums:
                alive = torch.as_tensor(lengths > t, device=self.device)
                real = to_tensor(trajs.frames[np.minimum(starts + t, starts + lengths - 1)], self.device)
                # [-1, 1] -> [0, 1] divides squared errors by 4
                err = (frames - real).pow(2).flatten(1).mean(1) / 4
                copy_err = (first - real).pow(2).flatten(1).mean(1) / 4
                sums[t][0] += float(err[alive].sum())
                sums[t][1] += float(copy_err[alive].sum())
                sums[t][2] += int(alive.sum())

    # -- state -----------------------------------------------------------------
    def _parts(self) -> dict:
        return {"net": self.net, "opt": self.opt, "rng": self.rng}

    def memory_bytes(self) -> int:
        return num_bytes(self.net)


@PREDICTORS.register("unet")
class UNetPredictor(EncDecPredictor):
    """The paper's predictor with U-Net skip connections (module docstring): the same training, state and use."""

    name = "unet"
    skips = True
