"""reach-v3: move the gripper to the goal (the red dot).

Success is a 5 cm ball around the goal, so a plain x-y-z path can enter it during
the horizontal leg after as few as 19 moves, shorter than any of the paper's reach
demonstrations (at least 23 frames). Crossing over at a height at least `CLEARANCE`
from the goal's keeps the ball out of reach until the final vertical leg: every
episode then spans the whole horizontal distance (at least 20 moves along y, since
goals lie 20-30 cm beyond the start) plus a few vertical moves. The crossing height
is the start height when that is already clear, else the clear height nearer to it,
so the detour stays small.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crilx.experts.base import EXPERTS
from crilx.experts.waypoint import Waypoint, WaypointExpert
from crilx.sim.env import DiscreteEnv

# beyond the 5 cm success radius even with 1 cm slack on each axis
CLEARANCE = 0.08
# lowest crossing height of the tool-centre point that keeps the fingers off the table
LOWEST = 0.06


def _goal(env: DiscreteEnv) -> np.ndarray:
    return np.asarray(env.unwrapped._target_pos, np.float64)


def crossing_height(start_z: float, goal_z: float) -> float:
    """The height nearest `start_z` that is at least CLEARANCE from `goal_z` (and not below LOWEST)."""
    if abs(start_z - goal_z) >= CLEARANCE:
        return start_z
    below = goal_z - CLEARANCE
    if start_z < goal_z and below >= LOWEST:
        return below
    return goal_z + CLEARANCE


@EXPERTS.register("reach-v3")
@dataclass
class ReachExpert(WaypointExpert):
    version: str = "2"

    def plan(self, env: DiscreteEnv) -> list[Waypoint]:
        goal = _goal(env)
        cross = crossing_height(float(env.tcp[2]), float(goal[2]))
        over = np.array([goal[0], goal[1], cross])
        return [Waypoint(lambda e: over, order="zxy"), Waypoint(_goal, order="z")]
