"""button-press-v3: press the button on the box's front face straight in, along +y.

The tool-centre point is lined up with the button in x and z while still in front
of it, then driven along +y past the press depth; Meta-World counts the press once
the button is within 2 cm of its hole, which ends the episode before the push target.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crilx.experts.base import EXPERTS
from crilx.experts.waypoint import Waypoint, WaypointExpert
from crilx.sim.env import DiscreteEnv

# aim this far beyond the hole so that the push never stops short of the success depth
OVERSHOOT = 0.03


def _button(env: DiscreteEnv) -> np.ndarray:
    return np.asarray(env.unwrapped._get_pos_objects(), np.float64)


def _pressed(env: DiscreteEnv) -> np.ndarray:
    u = env.unwrapped
    b = _button(env)
    return np.array([b[0], u._target_pos[1] + OVERSHOOT, b[2]])


@EXPERTS.register("button-press-v3")
@dataclass
class ButtonPressExpert(WaypointExpert):
    version: str = "1"

    def plan(self, env: DiscreteEnv) -> list[Waypoint]:
        return [Waypoint(_button, order="xz"), Waypoint(_pressed, order="xzy")]
