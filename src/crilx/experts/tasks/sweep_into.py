"""sweep-into-v3: slide the 4 cm cube into the hole in the table (a fixed goal ahead of the robot)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crilx.experts.base import EXPERTS
from crilx.experts.tasks.push import SlidingPushExpert
from crilx.sim.env import DiscreteEnv


@EXPERTS.register("sweep-into-v3")
@dataclass
class SweepIntoExpert(SlidingPushExpert):
    """The cube's centre within 5 cm (in the table plane) of the hole's centre, pushed like the puck.

    The cube may turn while pushed, so paths keep a wider berth (its corners reach 2.8 cm).
    """

    version: str = "1"
    clearance: float = 0.03
    start_tol: float = 0.01
    done_tol: float = 0.006

    def object_pos(self, env: DiscreteEnv) -> np.ndarray:
        return np.asarray(env.unwrapped._get_pos_objects(), np.float64)

    def goal_xy(self, env: DiscreteEnv) -> np.ndarray:
        return np.asarray(env.unwrapped._target_pos[:2], np.float64)
