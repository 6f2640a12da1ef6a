"""Do the generated reach first frames carry the goal? On a saved cril run restored at a stage's checkpoint, sample
the first-frame generator for reach and read the goal marker from each frame, beside the task's 25 real first
frames: how many frames show a goal at all, how many show more than one, and where the goal lies (its spread over
the table against the real goals', and each generated goal's distance to the nearest real one).

    python experiments/replay/probes/goal_spread.py RUN_DIR [STAGE] [N]

STAGE: the checkpoint to restore (default 1, right after reach's own stage); N: frames to sample (default 200).
A pixel is goal-green where G - max(R, B) > 60 (the marker is (0, 204, 0); the table, the arm and the wall are
below 0); a goal is a 4-connected group of such pixels, placed at its centroid, and the frame's goal is its largest.
"""
import sys
from pathlib import Path

import numpy as np
import torch
from rollout import quick_split, restore
from scipy import ndimage

from crilx.machine import describe

GREEN = 60


def goals(frames: np.ndarray) -> list[list[tuple[float, float, int]]]:
    """(N, 64, 64, 3) uint8 -> per frame, its goal-green groups as (row, col, pixels), largest first."""
    f = frames.astype(np.int16)
    mask = f[..., 1] - np.maximum(f[..., 0], f[..., 2]) > GREEN
    out = []
    for m in mask:
        lab, n = ndimage.label(m)
        groups = [(*ndimage.center_of_mass(m, lab, i), int((lab == i).sum())) for i in range(1, n + 1)]
        out.append(sorted(groups, key=lambda g: -g[2]))
    return out


def summary(label: str, frames: np.ndarray, real_xy: np.ndarray | None) -> np.ndarray:
    gs = goals(frames)
    shown = [g for g in gs if g]
    xy = np.array([g[0][:2] for g in shown]) if shown else np.zeros((0, 2))
    line = (f"| {label} | {len(frames)} | {len(shown) / len(frames):.2f} | {np.mean([len(g) > 1 for g in gs]):.2f} | "
            f"{np.mean([g[0][2] for g in shown]) if shown else 0:.1f} | ")
    line += f"{xy[:, 0].std():.1f}, {xy[:, 1].std():.1f} | " if len(xy) else "- | "
    if real_xy is not None and len(xy):
        d = np.linalg.norm(xy[:, None] - real_xy[None], axis=-1).min(1)
        line += f"{np.median(d):.1f} ({np.percentile(d, 90):.1f}) |"
    else:
        line += "- |"
    print(line)
    return xy


if __name__ == "__main__":
    src = Path(sys.argv[1])
    stage = int(sys.argv[2]) if len(sys.argv) > 2 else 1
    n = int(sys.argv[3]) if len(sys.argv) > 3 else 200
    torch.set_num_threads(1)
    cfg, parts = restore(src, stage)
    train, held = quick_split("reach-v3")
    real = np.concatenate([np.asarray(train.first_frames()), np.stack([f[0] for f, _ in held])])
    print(f"{src} at stage {stage}; CPU: {describe()['cpu']}\n")
    print("| first frames | frames | share with a goal | share with two or more | goal pixels | spread row, col (px) "
          "| to the nearest real goal: median (90th pct) px |")
    print("| --- | ---: | ---: | ---: | ---: | ---: | ---: |")
    real_xy = summary("real (20 training + 5 held-out)", real, None)
    torch.manual_seed(0)
    summary(f"generated, stage {stage}", np.asarray(parts.strategy.generator.sample(n, 0)), real_xy)
