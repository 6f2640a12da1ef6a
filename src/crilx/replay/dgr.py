"""dgr (original deep generative replay): independent states from a generator over all seen frames.

Each replayed state is labelled by the previous policy and stands alone (an
episode of one frame). How many are replayed per earlier task follows the
framework's parity rule by default: as many frames as a trajectory method
replays, i.e. (demonstrations of the new task) x (mean length of that task's
demonstrations). The paper instead generates 10 images per demonstration
("10 times more samples" than first frames), a design choice of its own:
`replay.sample_factor=10` asks for factor x (demonstrations of the new task).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch

from crilx.models.registry import FRAME_GENERATOR
from crilx.replay.base import REPLAYS, StageContext
from crilx.replay.diagnostics import save_replay_diagnostics
from crilx.replay.generative import build_part, fit_once, labelled
from crilx.trajectories import Trajectories


@REPLAYS.register("dgr")
class DGR:
    needs = (FRAME_GENERATOR,)
    keeps_real_data = False
    offline = False

    def __init__(self, cfg, num_tasks: int, device: torch.device, seed: int, sample_factor: int | None,
                 soft_labels: bool = False) -> None:
        """`soft_labels`: each replayed state carries the previous policy's distribution over the actions as its
        label (distillation), not only its likeliest action; as cril's option of the same name."""
        self.device = device
        self.soft_labels = bool(soft_labels)
        self.generator, self.budget = build_part(cfg, FRAME_GENERATOR, num_tasks, device, seed)
        self.sample_factor = None if sample_factor is None else int(sample_factor)
        self.mean_lengths: dict[int, float] = {}  # per learned task: its demonstrations' mean length

    def images_for(self, task: int, new_episodes: int) -> int:
        if self.sample_factor is not None:
            return self.sample_factor * new_episodes
        return max(1, int(round(new_episodes * self.mean_lengths[task])))

    def before_task(self, ctx: StageContext) -> Trajectories:
        parts = []
        for task in sorted(self.mean_lengths):
            n = self.images_for(task, ctx.new_episodes)
            frames = self.generator.sample(n, task)
            actions, targets = labelled(ctx.policy, frames, self.device, self.soft_labels)
            parts.append(Trajectories(frames, actions, np.arange(1, n + 1, dtype=np.int64),
                                      np.full(n, task, np.int64), replayed=True, targets=targets))
        replay = Trajectories.concat(parts)
        save_replay_diagnostics(ctx.diag_dir, replay, ctx.task_names)
        return replay

    def after_task(self, ctx: StageContext, real: Trajectories, mixed: Trajectories) -> dict[str, dict]:
        for task in ctx.tasks:
            self.mean_lengths[task] = float(real.of_task(task).lengths.mean())
        if ctx.last:
            return {}  # nothing is replayed after the last task
        frames, tasks = mixed.frames, mixed.frame_task()
        return {"generator": fit_once(ctx, self.generator, self.budget, "generator", (frames, tasks), lambda n, b:
                                      self.generator.fit(frames, tasks, n, b, progress=ctx.progress, log=ctx.log))}

    def state_dict(self) -> dict[str, Any]:
        return {"generator": self.generator.state_dict(), "mean_lengths": dict(self.mean_lengths)}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.generator.load_state_dict(state["generator"])
        self.mean_lengths = {int(t): float(v) for t, v in state["mean_lengths"].items()}

    def memory_bytes(self) -> int:
        return int(self.generator.memory_bytes())
