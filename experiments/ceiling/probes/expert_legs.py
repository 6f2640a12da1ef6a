"""An expert's legs on the first resets: the run-length code of its moves (e.g. "+zx14 -xx9 +yx22 stopx1"), the start
tcp and the object's place. Shows which legs have the same length on every reset (decided at the fixed start pose)
and which end at a place that changes with the reset. The probe behind "Height first" in `../README.md`.

usage: python expert_legs.py TASK [N]   (resets 0..N-1, default 8; no rendering)
"""

import sys
from itertools import groupby

import numpy as np

from crilx.experts import make_expert
from crilx.experts.base import run_expert
from crilx.sim.actions import NAMES
from crilx.sim.env import DiscreteEnv

task = sys.argv[1]
env = DiscreteEnv(task, render=False)
expert = make_expert(task)
print(f"{task}, expert version {expert.version}")
for seed in range(int(sys.argv[2]) if len(sys.argv) > 2 else 8):
    ep = run_expert(env, expert, seed)
    env.reset(seed)
    legs = " ".join(f"{NAMES[a]}x{len(list(g))}" for a, g in groupby(ep.actions))
    print(seed, "success" if ep.success else "FAIL", ep.length, "start", np.round(env.tcp, 3),
          "object", np.round(np.asarray(env.unwrapped.obj_init_pos), 3), " ", legs)
env.close()
