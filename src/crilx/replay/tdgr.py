"""tdgr (trajectory DGR): whole state trajectories from a video generator, labelled by the previous policy.

Per earlier task it replays as many trajectories as the new task has
demonstrations, with lengths drawn from that task's demonstrations (the video
generator unrolls its recurrent motion codes for any length).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch

from crilx.models.registry import TRAJECTORY_GENERATOR
from crilx.replay.base import REPLAYS, StageContext
from crilx.replay.diagnostics import save_replay_diagnostics
from crilx.replay.generative import build_part, fit_once, labelled
from crilx.trajectories import Trajectories


@REPLAYS.register("tdgr")
class TDGR:
    needs = (TRAJECTORY_GENERATOR,)
    keeps_real_data = False
    offline = False

    def __init__(self, cfg, num_tasks: int, device: torch.device, seed: int, soft_labels: bool = False) -> None:
        """`soft_labels`: every replayed frame carries the previous policy's distribution over the actions as its
        label (distillation), not only its likeliest action; as cril's option of the same name."""
        self.device = device
        self.soft_labels = bool(soft_labels)
        self.generator, self.budget = build_part(cfg, TRAJECTORY_GENERATOR, num_tasks, device, seed)
        self.rng = np.random.default_rng(seed)
        self.lengths: dict[int, list[int]] = {}  # per learned task: its demonstrations' lengths

    def before_task(self, ctx: StageContext) -> Trajectories:
        parts = []
        for task in sorted(self.lengths):
            lengths = self.rng.choice(np.asarray(self.lengths[task]), size=ctx.new_episodes)
            clips = self.generator.sample_trajectories(ctx.new_episodes, task, lengths)
            episodes = [(c, *labelled(ctx.policy, c, self.device, self.soft_labels)) for c in clips]
            parts.append(Trajectories.from_episodes(episodes, task, replayed=True))
        replay = Trajectories.concat(parts)
        save_replay_diagnostics(ctx.diag_dir, replay, ctx.task_names)
        return replay

    def after_task(self, ctx: StageContext, real: Trajectories, mixed: Trajectories) -> dict[str, dict]:
        for task in ctx.tasks:
            self.lengths[task] = real.of_task(task).lengths.tolist()
        if ctx.last:
            return {}  # nothing is replayed after the last task
        return {"generator": fit_once(ctx, self.generator, self.budget, "generator", (mixed,), lambda n, b:
                                      self.generator.fit(mixed, n, b, progress=ctx.progress, log=ctx.log))}

    def state_dict(self) -> dict[str, Any]:
        return {"generator": self.generator.state_dict(), "lengths": dict(self.lengths),
                "rng": self.rng.bit_generator.state}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.generator.load_state_dict(state["generator"])
        self.lengths = {int(k): list(v) for k, v in state["lengths"].items()}
        self.rng.bit_generator.state = state["rng"]

    def memory_bytes(self) -> int:
        return int(self.generator.memory_bytes())

