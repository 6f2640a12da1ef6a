"""What limits the first-frame replay over many tasks: the generator's steps per task, or training on its own samples?

The ten-task cril run's replay before task 7 had identifiability 0.00 for reach and sweep. This probe trains the
ten preset's WGAN-GP (width 32, task bias, batch 32, the paper's recipe) on the first frames of the first seven
tasks (20 training demonstrations each) in four ways, and scores each earlier task's samples with the framework's
fidelity figures against that task's held-out frames (the last 5 demonstrations):
  joint_200   all seven tasks' real first frames at once, 200 critic steps (what one stage's budget buys)
  joint_1400  the same, 1400 steps (the seven stages' budget together)
  cril_200    seven stages as cril trains it: stage j fits 200 steps on task j's real first frames and 20 samples
              of every earlier task from the previous stage's generator (warm start)
  cril_grow   the same with 200 x j steps at stage j (the budget growing with the tasks replayed)
  real        no generator: the held-out first frames (5 a task), the figures' ceiling
  real_traj   no generator: every 4th frame of the training demonstrations, scored as a run scores replayed
              trajectories (against every frame of the held-out ones)
Usage: CRILX_DATA=... python gen_budget.py [CONDITION ...]  -> one JSON line per condition on stdout.
"""
import json
import sys
import time

import numpy as np
import torch

from crilx.config import compose_config
from crilx.data.store import DemoStore
from crilx.models.registry import FRAME_GENERATORS
from crilx.replay.fidelity import features, identifiability, kid
from crilx.sources import spec_for_task

torch.set_num_threads(1)
TASKS = ["reach-v3", "button-press-v3", "drawer-open-v3", "door-open-v3", "sweep-v3", "push-v3", "sweep-into-v3"]


CFG = compose_config(["preset=ten"])  # the specs (expert versions, env settings, seed) a ten-task run loads


def episodes(task):
    """The task's 25 demonstrations (20 training, 5 held-out), read through the store from the ten preset's spec."""
    t = DemoStore(CFG.data.root).load(spec_for_task(task, CFG))
    return [np.asarray(t.episode(i)[0]) for i in range(t.num_episodes)]


eps = [episodes(t) for t in TASKS]
first = [np.stack([e[0] for e in ep[:20]]) for ep in eps]
# two references for the fidelity figures: the framework's (every frame of the held-out demonstrations, as the run
# scores replayed trajectories) and the first frames' own (the 20 training first frames of each task: a probe may
# read them; the held-out first frames, 5 a task, are too few to give a class its spread)
held_all = {i: features(np.concatenate(ep[20:])) for i, ep in enumerate(eps)}
train_first = {i: features(f) for i, f in enumerate(first)}


def build():
    return FRAME_GENERATORS.build("wgangp", num_tasks=10, device="cpu", seed=1, base_channels=32, task_bias=True)


def score(g, tasks):
    out = {}
    for i in tasks:
        f = features(g.sample(64, i)) if g is not None else features(np.stack([e[0] for e in eps[i][20:]]))
        out[TASKS[i]] = {"id_vs_heldout_frames": identifiability(f, i, held_all),
                         "id_vs_train_first": identifiability(f, i, train_first),
                         "kid_vs_train_first": kid(f, train_first[i])}
    return out


def real_trajectories():
    out = {}
    for i, ep in enumerate(eps):
        f = features(np.concatenate(ep[:20])[::4])
        out[TASKS[i]] = {"id_vs_heldout_frames": identifiability(f, i, held_all), "id_vs_train_first": None,
                         "kid_vs_train_first": None}
    return out


def joint(steps):
    g = build()
    g.fit(np.concatenate(first), np.repeat(np.arange(7), 20), steps, 32)
    return score(g, range(7))


def cril(steps_at):
    g = build()
    for j in range(7):
        replay = [g.sample(20, i) for i in range(j)]
        x = np.concatenate([first[j]] + replay)
        t = np.concatenate([np.full(20, j)] + [np.full(20, i) for i in range(j)])
        g.fit(x, t, steps_at(j + 1), 32)
    return score(g, range(7))


CONDITIONS = {"real": lambda: score(None, range(7)), "real_traj": real_trajectories, "joint_200": lambda: joint(200), "joint_1400": lambda: joint(1400),
              "cril_200": lambda: cril(lambda j: 200), "cril_grow": lambda: cril(lambda j: 200 * j)}
for name in sys.argv[1:] or list(CONDITIONS):
    t0 = time.time()
    res = CONDITIONS[name]()
    ids = [v["id_vs_train_first"] if v["id_vs_train_first"] is not None else v["id_vs_heldout_frames"]
           for v in res.values()]
    print(json.dumps({"condition": name, "seconds": round(time.time() - t0, 1), "mean_identifiability":
                      round(float(np.mean(ids)), 3), "tasks": res}), flush=True)
