"""coffee-button-v3: press the coffee machine's button (it faces the robot, -y) in by at least 1 cm."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crilx.experts.base import EXPERTS
from crilx.experts.waypoint import Waypoint, WaypointExpert
from crilx.sim.env import DiscreteEnv

# the +y finger plate's outer face lies this far ahead of the tool-centre point (gripper at effort 0)
FINGER_FACE_Y = 0.054
# the button's front face relative to the machine body (coffeemachine.xml, site buttonStart)
BUTTON_FROM_MACHINE = np.array([0.0, -0.22, 0.3])


@EXPERTS.register("coffee-button-v3")
@dataclass
class CoffeeButtonExpert(WaypointExpert):
    """Rise to the button's height at the start, line up in x, then advance along +y until the button gives.

    The paper's order is x, then y, then z; here z comes first, then x, then y. z is fixed before y so that
    the fingers never sweep into the machine's lower front, and before x because the top view shows height
    only as the gripper's scale: rising from the fixed start pose makes the 14 moves up the same in every
    episode, so the frame that ends them shows the arm where every demonstration switched. After x (version
    1) the switch came at a different place each time, and a policy trained on 20 demonstrations missed it
    and rose to the arm's limit in every failure (13 of 30; experiments/ceiling/README.md, "Height first").
    The press target lies 2.5 cm past the button's rest position (its travel is 3 cm), beyond the 1 cm
    Meta-World needs, so success comes before the last waypoint.
    """

    version: str = "2"

    def plan(self, env: DiscreteEnv) -> list[Waypoint]:
        button = np.asarray(env.unwrapped.obj_init_pos, np.float64) + BUTTON_FROM_MACHINE
        press = button + np.array([0.0, 0.025 - FINGER_FACE_Y, 0.0])
        return [Waypoint(lambda e: press, order="zxy")]
