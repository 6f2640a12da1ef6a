"""Does the next-frame predictor keep what does not move? Open-loop rollouts of held-out reach episodes under their
real moves, from their real first frames, with the quick preset's goal marker: how many marker-green pixels the
predicted frame still has h moves in (the real frames keep the marker in every frame), the error on the rest, and
how far the red arm has travelled (predicted against real), for predictor settings side by side.

    python experiments/replay/probes/marker_keep.py [TASK] [STEPS] [SEEDS]

Each arm is the quick preset's predictor (unet, width 32, rollout_steps 4, lr 2e-4, batch 32, STEPS updates:
default 200, the preset's) trained on the task's 20 training demonstrations, evaluated on its 5 held-out ones,
seeds 0..SEEDS-1 (default 3). `mse` is per pixel and channel on [0, 1] images against the real frame h moves in.
"""
import sys
import time

import numpy as np
import torch
from rollout import arm, open_loop, quick_split

from crilx.machine import describe
from crilx.models.registry import PREDICTORS
from crilx.sim.render import MARKER_RGB

torch.set_num_threads(1)
task = sys.argv[1] if len(sys.argv) > 1 else "reach-v3"
steps = int(sys.argv[2]) if len(sys.argv) > 2 else 200
seeds = int(sys.argv[3]) if len(sys.argv) > 3 else 3
HORIZONS = (1, 5, 10, 20, 40)
ARMS = {  # label: predictor settings beside the quick preset's
    "unet": {},
    "unet + input noise 0.1": {"input_noise": 0.1},
    "unet + anchor": {"anchor": True},
    "unet + anchor + input noise 0.1": {"anchor": True, "input_noise": 0.1},
}


def marker(frames: np.ndarray) -> np.ndarray:
    """(T, 64, 64, 3) uint8 -> marker-green pixels a frame (T,), within 40 of the marker's colour per channel."""
    return (np.abs(frames.astype(np.int16) - np.asarray(MARKER_RGB)).max(-1) < 40).sum((1, 2))


train, held = quick_split(task)
print(f"{task}, {steps} predictor updates, seeds 0-{seeds - 1}, CPU: {describe()['cpu']}")
real_px = np.concatenate([marker(f) for f, _ in held])
print(f"real frames: marker pixels a frame {real_px.mean():.1f} (min {real_px.min()})\n")
print("| predictor | " + " | ".join(f"@{h}: marker px / mse / travel pred:real" for h in HORIZONS) + " | fit s |")
print("| --- |" + " ---: |" * (len(HORIZONS) + 1))
for label, extra in ARMS.items():
    rows: dict[int, list] = {h: [] for h in HORIZONS}
    fit_s = 0.0
    for seed in range(seeds):
        p = PREDICTORS.build("unet", num_tasks=1, device="cpu", seed=seed, num_actions=7, base_channels=32,
                             code_dim=64, embed_dim=64, residual=True, lr=2e-4, rollout_steps=4, **extra)
        t0 = time.time()
        p.fit(train, steps, 32)
        fit_s += time.time() - t0
        for f, a in held:
            pred_a = open_loop(p, f, a, max(HORIZONS))
            T = len(pred_a)
            mp, cp, cr = marker(pred_a), arm(pred_a)[0], arm(f[:T])[0]
            for h in HORIZONS:
                if h < T:
                    mse = float((((pred_a[h].astype(np.float64) - f[h]) / 255) ** 2).mean())
                    rows[h].append((mp[h], mse, np.linalg.norm(cp[h] - cp[0]), np.linalg.norm(cr[h] - cr[0])))
    cells = []
    for h in HORIZONS:
        r = np.array(rows[h])
        cells.append(f"{r[:, 0].mean():.1f} / {r[:, 1].mean():.4f} / {r[:, 2].mean():.1f}:{r[:, 3].mean():.1f}")
    print(f"| {label} | " + " | ".join(cells) + f" | {fit_s / seeds:.0f} |", flush=True)
