"""rehearsal: keep every real demonstration seen (the upper bound; it breaks the storage rule)."""

from __future__ import annotations

from typing import Any

import numpy as np
import torch

from crilx.replay.base import REPLAYS, StageContext
from crilx.trajectories import Trajectories


@REPLAYS.register("rehearsal")
class Rehearsal:
    """Replays every real demonstration of the tasks learned so far; the buffer is what it must store."""

    needs = ()  # its buffer is real data, no model
    keeps_real_data = True
    offline = False

    def __init__(self, cfg, num_tasks: int, device: torch.device, seed: int) -> None:
        self.buffer = Trajectories.empty()

    def before_task(self, ctx: StageContext) -> Trajectories:
        return self.buffer

    def after_task(self, ctx: StageContext, real: Trajectories, mixed: Trajectories) -> dict[str, dict]:
        self.buffer = Trajectories.concat([self.buffer, _copy(real)])
        return {}

    def state_dict(self) -> dict[str, Any]:
        b = self.buffer
        return {"frames": b.frames, "actions": b.actions, "episode_ends": b.episode_ends, "task": b.task,
                "moves": b.moves}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.buffer = Trajectories(
            np.asarray(state["frames"]), np.asarray(state["actions"]), np.asarray(state["episode_ends"]),
            np.asarray(state["task"]), moves=None if state.get("moves") is None else np.asarray(state["moves"]),
        )

    def memory_bytes(self) -> int:
        return self.buffer.nbytes()


def _copy(t: Trajectories) -> Trajectories:
    """Detach from the memory-mapped store: the buffer is the method's own storage."""
    return Trajectories(np.array(t.frames), t.actions.copy(), t.episode_ends.copy(), t.task.copy(),
                        moves=None if t.moves is None else np.array(t.moves))
