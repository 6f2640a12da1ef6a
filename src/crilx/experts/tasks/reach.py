"""reach-v3: move the gripper to the goal (the red dot).

The paper's expert moves x, then y, then z straight to the goal. From the top view
that last leg is not readable: the camera looks straight down, so a goal's height
only shifts where its dot lands (by about as much as 5 cm of depth does), and
whether to go up or down at the end hinges on it. Over 60 resets 68% of the paper's
paths need a z leg, 66% of those upward.

This expert plans so that every decision is in the frame:
1. rise to `CROSSING` (the goals' highest), the same moves from the same start pose on
   every reset;
2. move in x until the gripper is `BESIDE` (6 cm) short of the camera ray through the
   goal, on the start's side, then in y level with the goal, then the last 6 cm in x
   onto the ray, where the gripper hides the dot;
3. descend along that ray, always -z, with a y (or x) move whenever the ray has drifted
   more than the tolerance away, until Meta-World reports success (5 cm from the goal).
The gripper is above the goal the whole time, so "down" is always right once the dot
is covered.

Why the side step (version 4): the gripper hides the dot from about 11 cm before it
reaches the ray when it comes in along y from the robot's side (version 3 moved x,
then y), so the last ten moves of version 3's y leg, and the decision to end it, were
taken on frames that do not show the goal. Coming in along x from 6 cm beside the ray,
the dot stays visible until the gripper is about 3 cm from it
(`experiments/ceiling/probes/reach_dot.py`). Stopping short on the start's side adds no
moves but where the ray lies within 6 cm of the start in x; lengths stay inside the
paper's 23 to 124 frames and the 80-move cap (`experiments/ceiling/`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crilx.experts.base import EXPERTS
from crilx.experts.waypoint import Waypoint, WaypointExpert
from crilx.sim.env import DiscreteEnv

# the highest goal Meta-World draws for reach-v3; crossing here keeps every goal at or below the gripper
CROSSING = 0.34
# how far beside the goal's camera ray (in x) the y leg runs: the dot stays in view there
BESIDE = 0.06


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
    version: str = "4"

    def plan(self, env: DiscreteEnv) -> list[Waypoint]:
        goal, cam = _goal(env), _camera(env)
        start = env.tcp
        risen = np.array([start[0], start[1], CROSSING])
        over = ray_point(cam, goal, CROSSING)
        side = 1.0 if over[0] <= start[0] else -1.0  # stay on the start's side of the ray
        beside = np.array([over[0] + side * BESIDE, start[1], CROSSING])
        level = np.array([beside[0], over[1], CROSSING])

        def down_the_ray(e: DiscreteEnv) -> np.ndarray:
            on_ray = ray_point(cam, goal, max(float(e.tcp[2]), float(goal[2])))
            return np.array([on_ray[0], on_ray[1], goal[2]])

        return [
            Waypoint(lambda e: risen, order="z"),
            Waypoint(lambda e: beside, order="x"),
            Waypoint(lambda e: level, order="y"),
            Waypoint(lambda e: over, order="x"),
            Waypoint(down_the_ray, order="yxz"),
        ]
