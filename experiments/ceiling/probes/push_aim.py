"""How far off the cube's centre line a sweep-v3 push may start and still succeed, with the open and the closed hand.

A policy's moves land on the 1 cm lattice of unit moves, and the frame places the cube to about a 1.9 cm pixel, so a
push whose success needs an aim of a few millimetres is not one a policy can copy from the frame. This probe runs the
sweep expert's plan (over the cube, down, along +x to the goal) with its sideways aim moved by `dy`, on the open hand
(its +y finger on the cube's centre line, as the expert pushes) and the closed one (`data.env.grip=task`: the fingers
meet at the tcp), with the expert's tracking of the cube's drift at its tolerance or none (a straight push from where
the hand came down). Each cell is the successes over the resets, with the mean moves an episode took (cap 200).

usage: python push_aim.py [RESETS]   (default 20; prints a markdown table)
"""

from __future__ import annotations

import sys

import numpy as np

from crilx.experts.waypoint import axis_move
from crilx.sim.env import DiscreteEnv, EnvSettings

PUSH_Z, BEHIND_X, OVERSHOOT, CAP = 0.015, -0.045, 0.03, 200
OFFSETS = (-0.02, -0.01, -0.005, 0.0, 0.005, 0.01, 0.02)
# (hand, grip setting, the finger's y from the tcp that meets the cube's centre line, tracking tolerance or None)
ARMS = (
    ("open, tracked to 6 mm (the expert's)", "open", -0.05, 0.006),
    ("open, straight push", "open", -0.05, None),
    ("closed, straight push", "task", 0.0, None),
    ("closed, tracked to 1 cm", "task", 0.0, 0.01),
)


def push(env: DiscreteEnv, seed: int, finger_y: float, dy: float, track: float | None) -> tuple[bool, int]:
    env.reset(seed)
    u = env.unwrapped
    cube = np.asarray(u._get_pos_objects(), np.float64).copy()
    start = cube + np.array([BEHIND_X, finger_y + dy, 0.0])
    end_x = float(u._target_pos[0] + BEHIND_X + OVERSHOOT)

    def pushing() -> np.ndarray:
        y = np.asarray(u._get_pos_objects(), np.float64)[1] + finger_y + dy if track else start[1]
        return np.array([end_x, y, PUSH_Z])

    legs = [(lambda: np.array([start[0], start[1], env.tcp[2]]), "xy", 0.01),
            (lambda: np.array([start[0], start[1], PUSH_Z]), "z", 0.01),
            (pushing, "yx", track or 0.01)]
    leg = 0
    for move in range(1, CAP + 1):
        action = None
        while leg < len(legs):
            target, order, tol = legs[leg]
            action = axis_move(env.tcp, target(), order, tol)
            if action is not None:
                break
            leg += 1
        if action is None:
            return False, move
        if env.step(action)[1]:
            return True, move
    return False, CAP


def main(resets: int) -> None:
    print("| hand, aim | " + " | ".join(f"dy {d * 100:+.1f} cm" for d in OFFSETS) + " |")
    print("| --- |" + " ---: |" * len(OFFSETS))
    for name, grip, finger_y, track in ARMS:
        env = DiscreteEnv("sweep-v3", EnvSettings(grip=grip), render=False)
        cells = []
        for dy in OFFSETS:
            runs = [push(env, s, finger_y, dy, track) for s in range(resets)]
            cells.append(f"{sum(ok for ok, _ in runs)}/{resets} ({np.mean([n for _, n in runs]):.0f})")
        env.close()
        print(f"| {name} | " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 20)
