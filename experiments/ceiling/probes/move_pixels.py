"""How much of the frame one move changes, by axis: over an expert's first three resets, the pixels whose value
changes by more than 20 (of 255, in any channel) from one frame to the next, per move. The top view shows a height
move only as the gripper's scale; this puts a number on "only". The probe behind "Height first" in `../README.md`.

usage: python move_pixels.py TASK   (the quick preset's frames: goal marker)
"""

import sys

import numpy as np

from crilx.experts import make_expert
from crilx.experts.base import run_expert
from crilx.sim.actions import NAMES
from crilx.sim.env import DiscreteEnv, EnvSettings

task = sys.argv[1]
env = DiscreteEnv(task, EnvSettings(goal_marker=True))
expert = make_expert(task)
changed: dict[str, list[int]] = {}
for seed in range(3):
    ep = run_expert(env, expert, seed)
    f = ep.frames.astype(np.int16)
    for t in range(ep.length - 1):
        changed.setdefault(NAMES[ep.actions[t]], []).append(int((np.abs(f[t + 1] - f[t]).max(-1) > 20).sum()))
print(f"{task}, expert version {expert.version}: pixels changed by one move (of 4096)")
for name, counts in sorted(changed.items()):
    print(f"  {name}: {len(counts)} moves, median {int(np.median(counts))}, range {min(counts)}-{max(counts)}")
env.close()
