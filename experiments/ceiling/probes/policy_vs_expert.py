"""A single-task policy in closed loop against the expert on the same evaluation resets: for every failure, how it
ended, where the tcp stopped, and both action sequences as legs ("+zx14 -xx9 ..."), so the first leg where they
part is in view. The probe behind "Height first" in `../README.md`.

usage: python policy_vs_expert.py TASK RUN_DIR/checkpoints/stage1.pt [N]
       (the run's first N evaluation resets, default 30; the quick preset's frames: goal marker, stop rule 0.9)
"""

import sys
from collections import Counter
from itertools import groupby

import numpy as np
import torch

from crilx.eval.success import eval_seeds, policy_actor
from crilx.experts import make_expert, step_cap
from crilx.experts.base import run_expert
from crilx.models.policy import POLICIES
from crilx.sim.actions import NAMES
from crilx.sim.env import DiscreteEnv, EnvSettings
from crilx.sim.rollout import rollout


def legs(actions) -> str:
    return " ".join(f"{NAMES[a]}x{len(list(g))}" for a, g in groupby(actions))


task, ckpt = sys.argv[1], sys.argv[2]
n = int(sys.argv[3]) if len(sys.argv) > 3 else 30
policy = POLICIES.build("cnn")
policy.load_state_dict(torch.load(ckpt, weights_only=False)["parts"]["trainer"]["policy"])
act = policy_actor(policy, torch.device("cpu"), stop_threshold=0.9)
env = DiscreteEnv(task, EnvSettings(goal_marker=True))
expert = make_expert(task)
print(f"{task}, expert version {expert.version}, {ckpt}")
ends: Counter[str] = Counter()
for seed in eval_seeds(1000, task, 30)[:n]:
    shown = run_expert(env, expert, seed)
    ep = rollout(env, act, seed, step_cap(task))
    ends[ep.end] += 1
    if not ep.success:
        print(f"reset {seed}: {ep.end} after {ep.length} moves, tcp {np.round(env.tcp, 3)}")
        print("   expert:", legs(shown.actions))
        print("   policy:", legs(ep.actions))
print("ends", dict(ends))
env.close()
