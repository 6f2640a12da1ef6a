"""window-open-v3: slide the window open along +x by pushing its handle bar."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crilx.experts.base import EXPERTS
from crilx.experts.waypoint import Waypoint, WaypointExpert
from crilx.sim.env import DiscreteEnv

LEFT_FINGER_Y = 0.049  # the +y finger's centre (claw and pad span 4.4-5.4 cm) from the tcp, gripper at effort 0
# the vertical handle bar relative to the window body at rest (window_horiz.xml)
BAR_FROM_WINDOW = np.array([-0.014, -0.095, 0.0])
STANDOFF = 0.033  # finger centre to bar axis before the push: bar radius, finger half-width, 1 cm margin
TRAVEL = 0.2  # the sash's full slide; Meta-World wants at least 19 cm of it


@EXPERTS.register("window-open-v3")
@dataclass
class WindowOpenExpert(WaypointExpert):
    """Bring the +y finger beside the bar's -x side (height first, then x far from the window, then y), then
    push +x to the stop.

    The paper's order is x, then y, then z. Here the 3 cm descent comes first, from the fixed start pose, so
    that it is the same three moves at the same place in every episode: the top view shows height only as the
    gripper's scale, and with the descent after y (version 1) a policy trained on 20 demonstrations kept
    descending in 3 of its 5 failures (experiments/ceiling/README.md, "Height first").

    The other finger and the palm stay on the robot's side of the bar, clear of the frame;
    the tcp sits 4 cm under the bar's middle so the finger plate covers the bar's length.
    The approach aims within 6 mm (not the usual 1 cm): the finger is 1 cm thick and the
    bar 1.6 cm, so a 1 cm miss lets the finger graze the bar and slip past it. The push
    aims 2 cm beyond the sash's full travel so that it only ends at the stop.
    """

    version: str = "2"

    def plan(self, env: DiscreteEnv) -> list[Waypoint]:
        bar = np.asarray(env.unwrapped.obj_init_pos, np.float64) + BAR_FROM_WINDOW
        start = np.array([bar[0] - STANDOFF, bar[1] - LEFT_FINGER_Y, bar[2] - 0.04])
        end = start + np.array([TRAVEL + 0.02, 0.0, 0.0])
        return [Waypoint(lambda e: start, order="zxy", tol=0.006), Waypoint(lambda e: end, order="x")]
