"""finetune: no replay at all (the lower bound)."""

from __future__ import annotations

from typing import Any

import torch

from crilx.replay.base import REPLAYS, StageContext
from crilx.trajectories import Trajectories


@REPLAYS.register("finetune")
class Finetune:
    needs = ()  # no models of its own
    keeps_real_data = False
    offline = False

    def __init__(self, cfg, num_tasks: int, device: torch.device, seed: int) -> None:
        pass

    def before_task(self, ctx: StageContext) -> Trajectories:
        return Trajectories.empty()

    def after_task(self, ctx: StageContext, real: Trajectories, mixed: Trajectories) -> dict[str, dict]:
        return {}

    def state_dict(self) -> dict[str, Any]:
        return {}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        pass

    def memory_bytes(self) -> int:
        return 0
