"""How many goals do the first-frame generator's reach samples carry, against the number of bias images a task?

The quick preset's WGAN-GP (`budget.gan_task_bias_modes` images a task, each the mean of an equal group of the
task's real first frames along their first principal component) fitted as cril's first stage fits it (reach's 20
training first frames, the preset's steps and batch), then sampled; each sample's goal read as `goal_spread.py`
reads it, beside the 25 real first frames.

    python experiments/replay/probes/bias_modes.py MODES [MODES ...]

Per setting: the share of samples with one goal, with two or more, the number of distinct goal places among the
samples (centroids 1.5 px apart or more count as two), and the median distance of a sample's goal to the nearest
real training goal and to the nearest held-out one (a generator that draws the training goals is near the first,
one that draws new goals where goals lie is near both).
"""
import sys
import time

import numpy as np
import torch
from goal_spread import goals
from rollout import quick_split

from crilx.config import compose_config
from crilx.machine import describe
from crilx.models.registry import FRAME_GENERATOR
from crilx.replay.generative import build_part


def places(xy: np.ndarray, apart: float = 1.5) -> int:
    kept: list[np.ndarray] = []
    for p in xy:
        if all(np.linalg.norm(p - q) >= apart for q in kept):
            kept.append(p)
    return len(kept)


def centroids(frames: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    gs = goals(frames)
    return np.array([g[0][:2] for g in gs if g]).reshape(-1, 2), np.array([len(g) for g in gs])


torch.set_num_threads(1)
train, held = quick_split("reach-v3")
first = np.asarray(train.first_frames())
real_xy, _ = centroids(first)
held_xy, _ = centroids(np.stack([f[0] for f, _ in held]))
print(f"CPU: {describe()['cpu']}; reach's {len(first)} training first frames: {places(real_xy)} goal places\n")
print("| bias images | fit s | samples | one goal | two or more | goal places | to the nearest training goal, median px "
      "| to the nearest held-out goal, median px |")
print("| ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
for modes in map(int, sys.argv[1:]):
    cfg = compose_config(["+method=cril", "preset=quick", f"budget.gan_task_bias_modes={modes}"])
    gen, budget = build_part(cfg, FRAME_GENERATOR, 3, torch.device("cpu"), int(cfg.seed))
    t0 = time.perf_counter()
    gen.fit(first, np.zeros(len(first), np.int64), budget.steps_for(1), budget.batch_size)
    fit_s = time.perf_counter() - t0
    torch.manual_seed(0)
    xy, count = centroids(np.asarray(gen.sample(200, 0)))
    to_train = np.linalg.norm(xy[:, None] - real_xy[None], axis=-1).min(1)
    to_held = np.linalg.norm(xy[:, None] - held_xy[None], axis=-1).min(1)
    print(f"| {modes} | {fit_s:.0f} | 200 | {np.mean(count == 1):.2f} | {np.mean(count > 1):.2f} | {places(xy)} | "
          f"{np.median(to_train):.1f} | {np.median(to_held):.1f} |", flush=True)
