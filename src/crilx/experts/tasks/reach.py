"""reach-v3: move the gripper to the goal (the red dot).

The paper's expert moves x, then y, then z straight to the goal. From the top view
that last leg is not readable: the camera looks straight down, so a goal's height
only shifts where its dot lands (by about as much as 5 cm of depth does), and
whether to go up or down at the end hinges on it. Over 60 resets 68% of the paper's
paths need a z leg, 66% of those upward.

This expert (version 5) plans so that every decision is in the frame:
1. rise to `CROSSING` (the goals' highest), the same moves from the same start pose on
   every reset;
2. move level until the gripper sits on the camera ray through the goal, where it covers
   the dot. The order of the two level legs follows what the frames show:
   - with the goal marker (`data.env.goal_marker`, the dot drawn over the gripper): y
     first, until the gripper is level with the ray beside the goal (at most 9 cm off
     in x, so both are in view close together), then x onto the goal, a leg that ends
     on the marker itself;
   - without it (the paper's frames): x first, then y (version 3's plan). The dot is
     hidden under the gripper for the last 12 cm of either plan, and on these frames x
     first was measured better in closed loop;
3. descend along that ray, always -z, with a y (or x) move whenever the ray has drifted
   more than the tolerance away, until Meta-World reports success (5 cm from the goal).
The gripper is above the goal the whole time, so "down" is always right once the dot
is covered. Lengths stay inside the paper's 23 to 124 frames (see
`experiments/ceiling/`).

With x first, the x leg ends on a comparison between the gripper and a dot 10 to 15
pixels away in y, and single-task policies replay a fixed number of x moves whatever
the goal, marker or not; y first with the marker is the plan whose every leg ends on
something close by in the frame (`experiments/ceiling/README.md`, "The goal in view").
Version 4 was a side-step plan, measured worse and dropped.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crilx.experts.base import EXPERTS
from crilx.experts.waypoint import Waypoint, WaypointExpert
from crilx.sim.env import DiscreteEnv

# the highest goal Meta-World draws for reach-v3; crossing here keeps every goal at or below the gripper
CROSSING = 0.34


def _goal(env: DiscreteEnv) -> np.ndarray:
    return np.asarray(env.unwrapped._target_pos, np.float64)


def _camera(env: DiscreteEnv) -> np.ndarray:
    """Position of the env's rendering camera (the top view looks straight down from it)."""
    import mujoco

    model = env.unwrapped.model
    cam = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, env.settings.camera)
    return np.asarray(model.cam_pos[cam], np.float64)


def ray_point(camera: np.ndarray, goal: np.ndarray, z: float) -> np.ndarray:
    """The point at height `z` on the line from the camera through the goal (where the dot is hidden)."""
    s = (camera[2] - z) / (camera[2] - goal[2])
    return camera + s * (goal - camera)


@EXPERTS.register("reach-v3")
@dataclass
class ReachExpert(WaypointExpert):
    version: str = "5"

    def plan(self, env: DiscreteEnv) -> list[Waypoint]:
        goal, cam = _goal(env), _camera(env)
        start = env.tcp
        risen = np.array([start[0], start[1], CROSSING])
        over = ray_point(cam, goal, CROSSING)

        def down_the_ray(e: DiscreteEnv) -> np.ndarray:
            on_ray = ray_point(cam, goal, max(float(e.tcp[2]), float(goal[2])))
            return np.array([on_ray[0], on_ray[1], goal[2]])

        return [
            Waypoint(lambda e: risen, order="z"),
            Waypoint(lambda e: over, order="yx" if env.settings.goal_marker else "xy"),
            Waypoint(down_the_ray, order="yxz"),
        ]
