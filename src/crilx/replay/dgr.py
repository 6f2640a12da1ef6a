"""dgr (original deep generative replay): independent states from a generator over all seen frames.

Each replayed state is labelled by the previous policy and stands alone (an
episode of one frame). As in the paper, DGR replays `sample_factor` (10) times
more images than CRIL generates first frames: per earlier task,
sample_factor x (demonstrations of the new task).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch

from crilx.replay.base import REPLAYS, StageContext
from crilx.replay.diagnostics import save_replay_diagnostics
from crilx.replay.generative import build_generator, label_frames
from crilx.trajectories import Trajectories


@REPLAYS.register("dgr")
class StateReplay:
    keeps_real_data = False
    offline = False

    def __init__(self, cfg, num_tasks: int, device: torch.device, seed: int, **_: Any) -> None:
        self.device = device
        self.generator, self.budget = build_generator(cfg, num_tasks, device, seed)
        self.sample_factor = int(cfg.replay.get("sample_factor", 10))
        self.learned: list[int] = []

    def before_task(self, ctx: StageContext) -> Trajectories:
        parts = []
        n = self.sample_factor * ctx.new_episodes
        for task in self.learned:
            frames = self.generator.sample(n, task)
            actions = label_frames(ctx.policy, frames, self.device)
            parts.append(Trajectories(frames, actions, np.arange(1, n + 1, dtype=np.int64),
                                      np.full(n, task, np.int64), replayed=True))
        replay = Trajectories.concat(parts)
        save_replay_diagnostics(ctx.diag_dir, replay, ctx.task_names)
        return replay

    def after_task(self, ctx: StageContext, real: Trajectories, replay: Trajectories) -> None:
        self.learned = sorted(set(self.learned) | set(ctx.tasks))
        if ctx.last:
            return  # nothing is replayed after the last task
        mixed = Trajectories.concat([real, replay])
        self.generator.fit(mixed.frames, mixed.frame_task(), self.budget.steps, self.budget.batch_size,
                           progress=ctx.progress, log=ctx.log)

    def state_dict(self) -> dict[str, Any]:
        return {"generator": self.generator.state_dict(), "learned": list(self.learned)}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.generator.load_state_dict(state["generator"])
        self.learned = [int(t) for t in state["learned"]]

    def memory_bytes(self) -> int:
        return int(self.generator.memory_bytes())
