"""faucet-open-v3: swing the faucet handle a quarter turn, from pointing at the robot (-y) to +x."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crilx.experts.base import EXPERTS
from crilx.experts.waypoint import Waypoint, WaypointExpert
from crilx.sim.env import DiscreteEnv

LEFT_FINGER_Y = 0.049  # the +y finger's centre (claw and pad span 4.4-5.4 cm) from the tcp, gripper at effort 0
HANDLE_Z = 0.125  # the handle's axis height above the faucet base
PUSH_RADIUS = 0.13  # where along the 17.5 cm handle the finger pushes
STANDOFF = 0.045  # finger centre to handle axis before the push: handle radius, finger half-width, margin


@EXPERTS.register("faucet-open-v3")
@dataclass
class FaucetOpenExpert(WaypointExpert):
    """Push the handle round with the +y finger, walking that finger along an arc about the hinge.

    The handle only counts as open near its 90 degree stop, so the finger is led to the
    stop itself; the finger hangs a little below the handle axis so that its plate spans
    the handle. Success is reported on the way, before the last arc point.
    """

    version: str = "1"
    arc_degrees: tuple[float, ...] = (30.0, 60.0, 90.0)

    def plan(self, env: DiscreteEnv) -> list[Waypoint]:
        base = np.asarray(env.unwrapped.obj_init_pos, np.float64)
        z = base[2] + HANDLE_Z - 0.025

        def tcp_for_finger(x: float, y: float) -> np.ndarray:
            return np.array([x, y - LEFT_FINGER_Y, z])

        start = tcp_for_finger(base[0] - STANDOFF, base[1] - PUSH_RADIUS)
        above = start + np.array([0.0, 0.0, 0.05])
        plan = [Waypoint(lambda e: above, order="xyz"), Waypoint(lambda e: start, order="z")]
        for deg in self.arc_degrees:
            t = np.radians(deg)
            p = tcp_for_finger(base[0] + PUSH_RADIUS * np.sin(t), base[1] - PUSH_RADIUS * np.cos(t))
            plan.append(Waypoint(lambda e, p=p: p, order="xy"))
        return plan
