"""Does an imagined reach trajectory show the gripper rising? Reach's expert first rises 18 moves to a fixed crossing
height, which the top view shows only as the gripper growing and changing shade where it stands. On a saved cril run
restored right after reach's own stage, roll the run's predictor out along each held-out reach demonstration under
the expert's own moves from its real first frame, and read, h moves in: the gripper's red pixels (real / imagined),
and how far the frame has changed from the first one over the pixels the real gripper covers at h or at 0 (mean
absolute difference, 0-255; real / imagined). A predictor that draws the rise changes those pixels as the real frames
do; one that blends the first frame back in keeps them as they were.

    python experiments/replay/probes/rise.py RUN_DIR [RUN_DIR ...] [--refit KEY=VALUE ...]

--refit: instead of each run's own predictor, one refit from its predictor config with these settings changed, as
plan_success.py refits it.
"""
import argparse
from pathlib import Path

import numpy as np
import torch
from rollout import arm, arm_mask, open_loop, refit, restore

from crilx.machine import describe

HORIZONS = (1, 6, 12, 18, 24)
ap = argparse.ArgumentParser()
ap.add_argument("runs", type=Path, nargs="+")
ap.add_argument("--refit", nargs="*", default=None, metavar="KEY=VALUE")
args = ap.parse_args()
torch.set_num_threads(1)


for run in args.runs:
    cfg, parts = restore(run, 1)
    predictor, label = parts.strategy.predictor, "the run's predictor"
    if args.refit is not None:
        predictor, label = refit(cfg, parts, args.refit)
    parts.stream.begin_stage(0, [0])
    held = parts.stream.heldout(0, "diagnostics")
    rows: dict[int, list] = {h: [] for h in HORIZONS}
    for i in range(held.num_episodes):
        f, a = held.episode(i)
        pred = open_loop(predictor, f, a, max(HORIZONS))
        real = f[: len(pred)]
        nr, npred = arm(real)[1], arm(pred)[1]
        for h in HORIZONS:
            if h < len(pred):
                m = arm_mask(real[h : h + 1])[0] | arm_mask(real[:1])[0]
                dr = np.abs(real[h].astype(np.int16) - real[0])[m].mean()
                dp = np.abs(pred[h].astype(np.int16) - pred[0])[m].mean()
                rows[h].append((nr[h], npred[h], dr, dp))
    print(f"{run} after stage 0, reach-v3, {label}, {held.num_episodes} held-out demonstrations; CPU: {describe()['cpu']}")
    print("| moves in | gripper red px, real / imagined | change from the first frame on the gripper, real / imagined |")
    print("| ---: | ---: | ---: |")
    for h, r in rows.items():
        if r:
            r = np.asarray(r, float).mean(0)
            print(f"| {h} | {r[0]:.1f} / {r[1]:.1f} | {r[2]:.1f} / {r[3]:.1f} |")
    print()
