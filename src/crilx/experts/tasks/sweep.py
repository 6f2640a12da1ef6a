"""sweep-v3: push the cube along +x across the table to the goal at its right-hand side.

With the gripper effort fixed at 0 the cube cannot be held, so it is pushed with one
open finger (the fingers sit 5 cm either side of the tool-centre point along y): the
centre is put 5 cm to the cube's -y side, so that the +y finger lines up with the
cube, lowered behind it and driven along +x. A thin finger on the centre line of
a cube's face is an unstable pusher (the cube turns and slides off sideways), so
during the push the finger follows the cube's y to within a few millimetres.
With the closed hand (`data.env.grip=task`, crilx.sim.grip) the fingers meet at the
centre and push as one 3 cm face, centred half a centimetre to the cube's -y side
(where it holds the cube's drift best: a straight push from anywhere within a
centimetre of that line succeeds on 20 resets of 20, the open finger's only from
within half a centimetre), so its y need only be followed to a centimetre.
Meta-World counts the sweep once the cube is within 5 cm of the goal.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crilx.experts.base import EXPERTS
from crilx.experts.waypoint import Waypoint, WaypointExpert
from crilx.sim.env import DiscreteEnv

# tool-centre point relative to the cube before the push: behind it in x, the open hand's +y finger on its centre
# line, or the closed hand's face just to its -y side
BEHIND = np.array([-0.045, -0.05, 0.0])
BEHIND_CLOSED = np.array([-0.045, -0.005, 0.0])
# pushing height of the tool-centre point (aimed low: the 1 cm tolerance stops it at ~2 cm, well below the 4 cm cube's top)
PUSH_Z = 0.015
# how closely the finger follows the cube's sideways drift; above half a move (~5 mm) so it cannot oscillate
TRACK_TOL = 0.006
TRACK_TOL_CLOSED = 0.01
# push this far past the goal so the push never stops short of the success radius
OVERSHOOT = 0.03


@EXPERTS.register("sweep-v3")
@dataclass
class SweepExpert(WaypointExpert):
    version: str = "1"

    def plan(self, env: DiscreteEnv) -> list[Waypoint]:
        u = env.unwrapped
        behind, track_tol = (BEHIND_CLOSED, TRACK_TOL_CLOSED) if env.effort else (BEHIND, TRACK_TOL)
        cube = np.asarray(u._get_pos_objects(), np.float64).copy()
        start = cube + behind
        over = np.array([start[0], start[1], env.tcp[2]])
        low = np.array([start[0], start[1], PUSH_Z])
        end_x = float(u._target_pos[0] + behind[0] + OVERSHOOT)

        def pushing(e: DiscreteEnv) -> np.ndarray:
            live = np.asarray(e.unwrapped._get_pos_objects(), np.float64)
            return np.array([end_x, live[1] + behind[1], PUSH_Z])

        return [
            Waypoint(lambda e: over, order="xy"),
            Waypoint(lambda e: low, order="z"),
            Waypoint(pushing, order="yx", tol=track_tol),
        ]
