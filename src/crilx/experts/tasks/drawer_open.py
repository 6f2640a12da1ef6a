"""drawer-open-v3: straddle the drawer handle with the open fingers and pull it out along -y.

The handle is a bar 4 cm in front of the drawer face. The open fingers sit 5 cm
either side of the tool-centre point along y, so with the centre just in front of
the bar the rear finger drops into the gap behind it, and pulling back drags the
bar along. Meta-World counts the drawer open once the handle is within 3 cm of its
goal, 20 cm out.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crilx.experts.base import EXPERTS
from crilx.experts.waypoint import Waypoint, WaypointExpert
from crilx.sim.env import DiscreteEnv

# handle reference point (Meta-World's) relative to the closed drawer body
HANDLE = np.array([0.0, -0.16, 0.09])
# tool-centre point relative to the handle reference: rear finger in the gap, fingertips below the bar
STRADDLE = np.array([0.0, -0.01, -0.02])
# while pulling, the rear finger presses on the bar's front: the centre trails the handle by this much
PULL_LAG = 0.05
# crossing height: the fingertips stay above the handle bar and the drawer face
ABOVE = 0.17
# pull this far past the goal so the pull never stops short of the success radius
OVERSHOOT = 0.03


@EXPERTS.register("drawer-open-v3")
@dataclass
class DrawerOpenExpert(WaypointExpert):
    version: str = "1"

    def plan(self, env: DiscreteEnv) -> list[Waypoint]:
        # the drawer body is moved at reset without a forward pass, so read its placement, not the live frame
        u = env.unwrapped
        grip = np.asarray(u.obj_init_pos, np.float64) + HANDLE + STRADDLE
        over = np.array([grip[0], grip[1], ABOVE])
        pulled = np.array([grip[0], u._target_pos[1] - PULL_LAG - OVERSHOOT, grip[2]])
        return [
            Waypoint(lambda e: over, order="zxy"),
            Waypoint(lambda e: grip, order="z"),
            Waypoint(lambda e: pulled, order="y"),
        ]
