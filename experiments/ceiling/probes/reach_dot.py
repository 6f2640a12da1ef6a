"""Where the reach expert's level legs lose sight of the goal dot: version 3 (x, then y onto the ray; registered
until version 5 moved y first) against a side-step plan (x to 6 cm beside the ray, y, then the last 6 cm in x onto it), which was
tried as version 4 and measured worse in closed loop (`experiments/ceiling/README.md`).

For each reset it replays the expert and, on every frame of the level legs (after the rise, before the descent),
counts the goal's visible pixels (`object_pixels.Painter`: the site recoloured, two renders diffed). Printed per
plan: the distance from the gripper to the ray point at the last frame that still showed the dot, and how many
level-leg moves were decided on frames without it.

usage: python reach_dot.py [RESETS]   (default 20)
"""

from __future__ import annotations

import sys
from dataclasses import dataclass

import numpy as np
from object_pixels import Painter

from crilx.experts import make_expert
from crilx.experts.tasks.reach import CROSSING, ReachExpert, _camera, _goal, ray_point
from crilx.experts.waypoint import Waypoint
from crilx.sim.actions import STOP
from crilx.sim.env import DiscreteEnv

BESIDE = 0.06  # how far beside the goal's ray (in x) the side-step plan runs its y leg: the dot stays in view


@dataclass
class BesideTheRay(ReachExpert):
    """The side-step plan: rise, x to `BESIDE` short of the ray on the start's side, y level with the goal, then
    x onto the ray, then down it. It adds no moves but where the ray lies within 6 cm of the start in x."""

    version: str = "beside"

    def plan(self, env: DiscreteEnv) -> list[Waypoint]:
        full = super().plan(env)
        start, over = env.tcp, ray_point(_camera(env), _goal(env), CROSSING)
        side = 1.0 if over[0] <= start[0] else -1.0
        beside = np.array([over[0] + side * BESIDE, start[1], CROSSING])
        level = np.array([beside[0], over[1], CROSSING])
        return [full[0], Waypoint(lambda e: beside, order="x"), Waypoint(lambda e: level, order="y"),
                Waypoint(lambda e: over, order="x"), full[-1]]


@dataclass
class XThenY(ReachExpert):
    """Version 3, registered before version 5: x first, then y onto the ray, then down it. Its version string is
    the one its demonstrations were cached under, so runs with it find them."""

    version: str = "3"

    def plan(self, env: DiscreteEnv) -> list[Waypoint]:
        full = super().plan(env)
        over = ray_point(_camera(env), _goal(env), CROSSING)
        return [full[0], Waypoint(lambda e: over, order="xy"), full[-1]]


@dataclass
class YThenX(ReachExpert):
    """Version 3 with its level legs swapped: y level with the ray point first (beside the goal, so the gripper
    does not pass over the dot), then x onto it, then down it. The same moves, in another order: version 5's plan,
    under the version string its probe runs were cached with."""

    version: str = "y-then-x"

    def plan(self, env: DiscreteEnv) -> list[Waypoint]:
        full = super().plan(env)
        over = ray_point(_camera(env), _goal(env), CROSSING)
        return [full[0], Waypoint(lambda e: over, order="yx"), full[-1]]


def probe(expert: ReachExpert, resets: int) -> dict[str, float]:
    env = DiscreteEnv("reach-v3")
    mujoco = env._mujoco
    last_seen, blind, moves = [], 0, 0
    for seed in range(resets):
        frame = env.reset(seed)
        expert.reset(env)
        painter = Painter(env, mujoco)
        over = ray_point(_camera(env), _goal(env), CROSSING)
        seen_at = None
        for _ in range(80):
            a = expert.act(env, frame)
            if a == STOP or a == 6:  # the descent starts (or the episode ends)
                break
            if a in (1, 2, 3, 4):
                moves += 1
                if painter.goal_pixels(frame) >= 1:
                    seen_at = float(np.hypot(*(env.tcp[:2] - over[:2])))
                else:
                    blind += 1
            frame, done = env.step(a)
            if done:
                break
        last_seen.append(np.nan if seen_at is None else seen_at)
    env.close()
    return {"last_seen_cm": 100 * float(np.nanmean(last_seen)), "last_seen_max_cm": 100 * float(np.nanmax(last_seen)),
            "blind_moves": blind / resets, "level_moves": moves / resets}


if __name__ == "__main__":
    resets = int(sys.argv[1]) if len(sys.argv) > 1 else 20
    print("| plan | level moves a demonstration | of them on frames without the dot | gripper to ray when the dot was "
          "last seen, cm (mean, max) |")
    print("| --- | ---: | ---: | ---: |")
    for name, expert in ((f"registered (version {make_expert('reach-v3').version}): y, x onto the ray",
                          make_expert("reach-v3")),
                         ("version 3: x, then y onto the ray", XThenY()),
                         ("side step: x to 6 cm beside, y, x", BesideTheRay()),
                         ("y, then x onto the ray", YThenX())):
        r = probe(expert, resets)
        print(f"| {name} | {r['level_moves']:.1f} | {r['blind_moves']:.1f} | {r['last_seen_cm']:.1f}, "
              f"{r['last_seen_max_cm']:.1f} |", flush=True)
