"""joint: the offline model, trained once on every task's real data (alpha_ideal of the Omega metrics)."""

from __future__ import annotations

from crilx.replay.base import REPLAYS
from crilx.replay.finetune import Finetune


@REPLAYS.register("joint")
class Joint(Finetune):
    """No replay, but a single stage over all tasks: the data layer then hands out every task's real data."""

    keeps_real_data = True
    offline = True
