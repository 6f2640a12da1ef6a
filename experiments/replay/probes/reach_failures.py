"""Where does a saved run's policy fail reach in the world? Closed loop on the 30 evaluation resets of reach from a
stage's checkpoint, the gripper read from the simulator after every move. Per episode: the offset from the camera
ray through the goal (the expert's target; cm, in the level plane) when the policy first moves -z after the rise
(the descent starts), the moves it made by kind, and how it ended.

    python reach_failures.py RUN_DIR STAGE [RUN_DIR STAGE ...]
"""
import sys
from pathlib import Path

import numpy as np
import torch

from rollout import restore

from crilx.eval.success import eval_seeds, policy_actor
from crilx.experts.tasks.reach import _camera, _goal, ray_point
from crilx.machine import describe
from crilx.sim.actions import NAMES, STOP
from crilx.sim.env import DiscreteEnv, EnvSettings

torch.set_num_threads(1)
TASK, N, CAP = "reach-v3", 30, 80
args = sys.argv[1:]
print(f"CPU: {describe()['cpu']}")
for run, stage in zip(args[::2], args[1::2], strict=True):
    cfg, parts = restore(Path(run), int(stage))
    policy = parts.trainer.policy
    act = policy_actor(policy, torch.device("cpu"), cfg.eval.get("stop_threshold"))
    env = DiscreteEnv(TASK, EnvSettings(**cfg.data.env))
    rows = []
    for s in eval_seeds(parts.evaluator.eval_seed, TASK, N):
        frame = env.reset(s)
        goal, cam = _goal(env), _camera(env)
        acts, off_at_descent, ok = [], None, False
        risen = False
        for _ in range(CAP):
            a = act(env, frame)
            tcp = env.tcp
            if tcp[2] > 0.30:
                risen = True
            if a == STOP:
                break
            if NAMES[a] == "-z" and risen and off_at_descent is None:
                r = ray_point(cam, goal, float(tcp[2]))
                off_at_descent = (100 * (tcp[0] - r[0]), 100 * (tcp[1] - r[1]))
            acts.append(a)
            frame, ok = env.step(a)
            if ok:
                break
        tcp = env.tcp
        r = ray_point(cam, goal, max(float(tcp[2]), float(goal[2])))
        final_off = (100 * (tcp[0] - r[0]), 100 * (tcp[1] - r[1]), 100 * (tcp[2] - goal[2]))
        counts = np.bincount(np.array(acts, int), minlength=7)
        rows.append((ok, len(acts), off_at_descent, final_off, counts))
    okn = sum(r[0] for r in rows)
    print(f"\n{run} after stage {int(stage) - 1}: reach {okn}/{N}")
    for ok, n, od, fo, c in rows:
        ods = "never" if od is None else f"dx {od[0]:+5.1f} dy {od[1]:+5.1f}"
        print(f"  {'ok  ' if ok else 'FAIL'} {n:3d} moves; off the ray when the descent starts: {ods}; at the end "
              f"dx {fo[0]:+5.1f} dy {fo[1]:+5.1f} dz {fo[2]:+5.1f} cm; "
              + " ".join(f"{NAMES[k]}{c[k]}" for k in range(1, 7) if c[k]))
    fails = [r for r in rows if not r[0]]
    od = np.array([r[2] for r in rows if r[2] is not None])
    if len(od):
        print(f"  |offset| at descent start (cm), median: successes "
              f"{np.median([np.hypot(*r[2]) for r in rows if r[0] and r[2] is not None] or [np.nan]):.1f}, "
              f"failures {np.median([np.hypot(*r[2]) for r in fails if r[2] is not None] or [np.nan]):.1f}; "
              f"failures that never descend {sum(r[2] is None for r in fails)}")
