"""Do imagined frames mislead the labelling policy? On a saved cril run restored at a stage's checkpoint (its policy is
the one that labels the next stage's replay, its predictor the one that imagines it), roll the predictor out along
each real reach demonstration under the expert's own moves, and label every real frame and its imagined twin with
the policy's likeliest move. Printed by how many moves into the rollout: how often the two labels agree, how often
the policy's label on the real frame is the expert's (its accuracy along the demonstration), and on the imagined
frame; and the imagined arm's travel beside the real one. Then the same agreement by the expert's move.

    python experiments/replay/probes/label_agreement.py RUN_DIR [--stage S] [--task I] [--refit KEY=VALUE ...]

--stage: the checkpoint to restore (default 1); --task: 0-based index of the task in the run (default 0, reach).
--refit: instead of the run's own predictor, one built from the run's predictor config with these settings
changed (none: the same config), trained as stage 1 trains it (the task's training demonstrations, the run's
predictor steps and batch, the run's seed), so that predictor settings compare under the same labelling policy.
Demonstrations are the run's own training and held-out splits.
"""
import argparse
from pathlib import Path

import numpy as np
import torch
from omegaconf import OmegaConf
from rollout import arm, open_loop, restore

from crilx.frames import to_tensor
from crilx.machine import describe
from crilx.models.registry import PREDICTOR
from crilx.replay.generative import build_part
from crilx.sim.actions import NAMES, NUM_ACTIONS

BINS = ((0, 1), (1, 5), (5, 10), (10, 20), (20, 40), (40, 80))

ap = argparse.ArgumentParser()
ap.add_argument("run", type=Path)
ap.add_argument("--stage", type=int, default=1)
ap.add_argument("--task", type=int, default=0)
ap.add_argument("--refit", nargs="*", default=None, metavar="KEY=VALUE")
args = ap.parse_args()
src, stage, task = args.run, args.stage, args.task
torch.set_num_threads(1)
cfg, parts = restore(src, stage)
policy, predictor = parts.trainer.policy.eval(), parts.strategy.predictor
name = parts.tasks[task]
parts.stream.begin_stage(task, [task])  # the task's own stage: its training split, as the run split it
train, held_t = parts.stream.training(task), parts.stream.heldout(task, "diagnostics")
held = [held_t.episode(i) for i in range(held_t.num_episodes)]
label = "the run's predictor"
if args.refit is not None:
    pcfg = OmegaConf.merge(cfg, OmegaConf.from_dotlist([f"predictor.{kv}" for kv in args.refit]))
    predictor, budget = build_part(pcfg, PREDICTOR, len(parts.tasks), "cpu", cfg.seed + 1 + 7, num_actions=NUM_ACTIONS)
    predictor.fit(train, budget.steps, budget.batch_size)
    label = f"refit ({', '.join(args.refit) or 'the same config'})"
episodes = {"training": [train.episode(i) for i in range(train.num_episodes)], "held-out": held}


def labels(frames: np.ndarray) -> np.ndarray:
    with torch.inference_mode():
        return policy(to_tensor(frames, "cpu")).argmax(1).numpy()


print(f"{src} at stage {stage}, {name}, {label}; CPU: {describe()['cpu']}\n")
print("| demonstrations | moves in | frames | labels agree (real : imagined) | policy = expert, real frame "
      "| policy = expert, imagined | arm travel imagined : real (px) |")
print("| --- | --- | ---: | ---: | ---: | ---: | ---: |")
by_move: dict[int, list] = {}
for split, eps in episodes.items():
    rows = {b: [] for b in BINS}
    for f, a in eps:
        pred = open_loop(predictor, f, a, len(f), task)
        lr, lp = labels(f[: len(pred)]), labels(pred)
        cr, cp = arm(f[: len(pred)])[0], arm(pred)[0]
        for t in range(len(pred)):
            by_move.setdefault(int(a[t]), []).append((lr[t] == lp[t], lr[t] == a[t], lp[t] == a[t]))
            for b in BINS:
                if b[0] <= t < b[1]:
                    rows[b].append((lr[t] == lp[t], lr[t] == a[t], lp[t] == a[t],
                                    np.linalg.norm(cp[t] - cp[0]), np.linalg.norm(cr[t] - cr[0])))
    for b, r in rows.items():
        if r:
            r = np.array(r, dtype=float)
            print(f"| {split} | {b[0]}-{b[1] - 1} | {len(r)} | {r[:, 0].mean():.2f} | {r[:, 1].mean():.2f} | "
                  f"{r[:, 2].mean():.2f} | {r[:, 3].mean():.1f} : {r[:, 4].mean():.1f} |", flush=True)
print("\n| the expert's move (all demonstrations) | frames | labels agree | policy = expert, real | policy = expert, imagined |")
print("| --- | ---: | ---: | ---: | ---: |")
for m in sorted(by_move):
    r = np.array(by_move[m], dtype=float)
    print(f"| {NAMES[m]} | {len(r)} | {r[:, 0].mean():.2f} | {r[:, 1].mean():.2f} | {r[:, 2].mean():.2f} |")
