"""sweep-into-v3: slide the 4 cm cube into the hole in the table, a fixed goal ahead of the robot.

The hole is a 16 cm square well 5 cm deep whose centre is the goal. A cube pushed in
along +y drops as soon as its back face clears the near rim, which leaves its centre
about 5 cm from the goal: on Meta-World's success radius. A fallen cube sits 1 cm
below the rim with its back against the near wall, so no finger fits behind it;
instead the expert presses a finger down on the cube's top and drags it further in by
friction (about 5 mm a move) until it counts as inside.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crilx.experts.base import EXPERTS
from crilx.experts.tasks.push import MINUS_FINGER_INNER, Hand, SlidingPushExpert, unit_move
from crilx.sim.env import DiscreteEnv

TABLE_TOP = 0.05  # this scene's table surface (the cube rests at z 0.07)
PRESS_Z = 0.031  # tcp height commanded when pressing on a fallen cube (its top is at z 0.04)


@EXPERTS.register("sweep-into-v3")
@dataclass
class SweepIntoExpert(SlidingPushExpert):
    """Push the cube like the puck (x to within 6 mm first, since the hole forgives little), then drag it in.

    The cube is pushed along +y from between the open fingers (or by the closed hand's
    block), so that when it drops the -y finger is already just behind it, ready to
    press on its top. The cube cannot
    turn (its inertia is huge), so its corners stay where its faces say.
    """

    version: str = "1"
    y_face: float = MINUS_FINGER_INNER
    clearance: float = 0.03
    start_tol: float = 0.01
    done_tol: float = 0.006

    def object_pos(self, env: DiscreteEnv) -> np.ndarray:
        return np.asarray(env.unwrapped._get_pos_objects(), np.float64)

    def goal_xy(self, env: DiscreteEnv) -> np.ndarray:
        return np.asarray(env.unwrapped._target_pos[:2], np.float64)

    def act(self, env: DiscreteEnv, frame: np.ndarray) -> int:
        obj = self.object_pos(env)
        if obj[2] < TABLE_TOP:
            return self._drag_in(self.hand(env), env.tcp, obj)
        return super().act(env, frame)

    def _drag_in(self, hand: Hand, tcp: np.ndarray, obj: np.ndarray) -> int:
        """Press the -y finger (the closed hand's block) on the fallen cube's top, over its back half, and move
        along +y."""
        back, front = hand.fingers_y[-1]  # the -y-most finger's span from the tcp
        over = np.array([obj[0], obj[1] - (back + front) / 2 - self.object_radius / 2])
        pressing = tcp[2] <= obj[2] + self.object_radius + 0.002  # resting on the top, not hovering over it
        finger_on_top = abs(tcp[0] - obj[0]) <= self.aim_tol + 0.005 and tcp[1] + back < obj[1] + 0.01
        if pressing:
            return unit_move(1, 1.0) if finger_on_top else unit_move(2, 1.0)
        err = over - tcp[:2]
        if np.all(np.abs(err) <= self.aim_tol):
            return unit_move(2, -1.0) if tcp[2] > PRESS_Z + self.aim_tol else unit_move(1, 1.0)
        if tcp[2] < TABLE_TOP + 0.005:
            return unit_move(2, 1.0)
        return unit_move(0, err[0]) if abs(err[0]) > self.aim_tol else unit_move(1, err[1])
