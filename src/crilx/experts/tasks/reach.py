"""reach-v3: move the gripper to the goal (the red dot)."""

from __future__ import annotations

from dataclasses import dataclass

from crilx.experts.base import EXPERTS
from crilx.experts.waypoint import Waypoint, WaypointExpert
from crilx.sim.env import DiscreteEnv


@EXPERTS.register("reach-v3")
@dataclass
class ReachExpert(WaypointExpert):
    def plan(self, env: DiscreteEnv) -> list[Waypoint]:
        return [Waypoint(lambda e: e.unwrapped._target_pos)]
