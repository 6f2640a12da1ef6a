"""Does the next-frame predictor move the arm? Open-loop rollouts of held-out button-press episodes under their real
moves, from their real first frames: how far the red arm's centroid has travelled from the first frame after h
moves, predicted against real, and how many pixels are arm-red (blur spreads the arm out). Also the per-move shift
of the real arm, which is what one prediction has to draw.

    python experiments/replay/probes/arm_motion.py STEPS,... [TASK] [PREDICTOR]

The predictor (a registered name: encdec, the paper's, or unet) is the quick preset's (width 32, rollout_steps 4,
lr 2e-4, batch 32), trained on the task's 20 training demonstrations; evaluated on its 5 held-out ones. `mse` is
the squared error per pixel and channel on [0, 1] images against the real frame h moves in.
"""
import sys
import time

import numpy as np
import torch
from rollout import arm, open_loop, quick_split

from crilx.models.registry import PREDICTORS

torch.set_num_threads(1)
steps = [int(s) for s in sys.argv[1].split(",")]
task = sys.argv[2] if len(sys.argv) > 2 else "button-press-v3"
name = sys.argv[3] if len(sys.argv) > 3 else "encdec"
HORIZONS = (1, 5, 10, 20, 40)
train, held = quick_split(task)
shift = np.concatenate([np.linalg.norm(np.diff(arm(train.episode(i)[0])[0], axis=0), axis=1) for i in range(20)])
print(f"{task}: real arm centroid shift per move, median {np.median(shift):.2f} px (mean {shift.mean():.2f})")

print(f"predictor {name}")
p = PREDICTORS.build(name, num_tasks=1, device="cpu", seed=7, num_actions=7, base_channels=32, code_dim=64,
                     embed_dim=64, residual=True, lr=2e-4, rollout_steps=4)
done, t0 = 0, time.time()
for s in steps:
    p.fit(train, s - done, 32)
    done = s
    rows = {h: [] for h in HORIZONS}
    for f, a in held:
        pred = open_loop(p, f, a, max(HORIZONS))
        T = len(pred)
        cp, npx = arm(pred)
        cr, nr = arm(f[:T])
        for h in HORIZONS:
            if h < T:
                mse = float((((pred[h].astype(np.float64) - f[h]) / 255) ** 2).mean())
                rows[h].append((np.linalg.norm(cr[h] - cr[0]), np.linalg.norm(cp[h] - cp[0]), nr[h], npx[h], mse))
    cells = []
    for h in HORIZONS:
        r = np.array(rows[h])
        cells.append(f"@{h}: travel real {r[:, 0].mean():.1f} pred {r[:, 1].mean():.1f} px, red px real {r[:, 2].mean():.0f} pred {r[:, 3].mean():.0f}, mse {r[:, 4].mean():.4f}")
    print(f"steps {s} ({time.time() - t0:.0f} s): " + "; ".join(cells), flush=True)
