"""door-open-v3: straddle the door handle's grip bar with the open fingers and swing the door open.

The grip bar runs along x, 6-9 cm in front of the door; the open fingers sit 5 cm
either side of the tool-centre point along y, so with the centre on the bar the rear
finger drops in behind it. The door then turns about its vertical hinge, so the pull
follows the handle's arc: the target is the grip point carried a fixed angle ahead
of the door's current angle, which turns the axis-by-axis moves into a staircase
along the arc. Meta-World counts the door open once the handle is within 8 cm (in x)
of its goal, after roughly 80-95 degrees of swing.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crilx.experts.base import EXPERTS
from crilx.experts.waypoint import Waypoint, WaypointExpert
from crilx.sim.env import DiscreteEnv

# tool-centre point relative to the handle reference: on the bar's grip, fingertips below its axis
GRIP = np.array([0.02, 0.0, -0.03])
# crossing height: the fingertips pass above the grip bar (top at z ~0.17)
ABOVE = 0.21
# how far ahead of the door's angle the pull aims (radians; the door opens towards negative angles)
LEAD = 0.3
# the arc ends here, past every reset's success angle; the expert stops if the door gets there without success
FINAL_ANGLE = -1.9


def _rotate_z(v: np.ndarray, angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]])


@EXPERTS.register("door-open-v3")
@dataclass
class DoorOpenExpert(WaypointExpert):
    version: str = "1"

    def plan(self, env: DiscreteEnv) -> list[Waypoint]:
        u = env.unwrapped
        hinge = np.asarray(u.data.xanchor[u.model.joint("doorjoint").id], np.float64).copy()
        grip = np.asarray(u._get_pos_objects(), np.float64) + GRIP
        over = np.array([grip[0], grip[1], ABOVE])
        arm = grip - hinge

        def along_arc(e: DiscreteEnv) -> np.ndarray:
            angle = float(e.unwrapped.data.qpos[e.unwrapped.door_qpos_adr])
            return hinge + _rotate_z(arm, max(angle - LEAD, FINAL_ANGLE))

        return [
            Waypoint(lambda e: over, order="zxy"),
            Waypoint(lambda e: grip, order="z"),
            Waypoint(along_arc, order="xy"),
        ]
