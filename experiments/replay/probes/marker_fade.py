"""Does an imagined reach trajectory keep the goal marker? On a saved cril run restored right after reach's own stage,
roll the run's predictor out along each held-out reach demonstration under the expert's own moves from its real
first frame, and read the green goal marker (pixels with G - max(R, B) above a threshold) h moves in: how many
pixels the imagined frame keeps against the real one, and how far its centre lies from the real marker's; beside
it, how far the imagined arm's centroid lies from the real arm's. reach's level legs end, and its x leg is decided,
38-41 moves in (section 17), on where the marker sits against the gripper.

    python experiments/replay/probes/marker_fade.py RUN_DIR [--stale] [--green 60]

--stale: read the demonstrations with the first frames as recorded before e5bf709 (`data.env.forward_at_reset=false`:
the goal drawn where an earlier reset left it, 3.9 px from this episode's goal in the median on reach).
"""
import argparse
from pathlib import Path

import numpy as np
import torch
from rollout import arm, open_loop, restore

from crilx.machine import describe

HORIZONS = (1, 10, 20, 30, 40, 50)
ap = argparse.ArgumentParser()
ap.add_argument("run", type=Path)
ap.add_argument("--stale", action="store_true")
ap.add_argument("--green", type=int, default=60)
args = ap.parse_args()
torch.set_num_threads(1)
cfg, parts = restore(args.run, 1, {"forward_at_reset": False} if args.stale else None)
parts.stream.begin_stage(0, [0])
held = parts.stream.heldout(0, "diagnostics")


def marker(frames: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    f = frames.astype(np.int16)
    m = (f[..., 1] - np.maximum(f[..., 0], f[..., 2])) > args.green
    ys, xs = np.mgrid[:64, :64]
    n = m.sum((1, 2))
    return n, np.stack([(ys * m).sum((1, 2)), (xs * m).sum((1, 2))], 1) / np.maximum(n, 1)[:, None]


rows: dict[int, list] = {h: [] for h in HORIZONS}
for i in range(held.num_episodes):
    f, a = held.episode(i)
    pred = open_loop(parts.strategy.predictor, f, a, len(f))
    (nr, cr), (npr, cpr) = marker(f[: len(pred)]), marker(pred)
    ar, ap_ = arm(f[: len(pred)])[0], arm(pred)[0]
    for h in HORIZONS:
        if h < len(pred):
            rows[h].append((nr[h], npr[h], np.linalg.norm(ar[h] - ap_[h]),
                            np.linalg.norm(cr[h] - cpr[h]) if npr[h] else np.nan))
first = "as recorded before e5bf709 (stale goal)" if args.stale else "drawn after a forward pass"
print(f"{args.run} after stage 0, reach-v3, {held.num_episodes} held-out demonstrations, first frames {first}, "
      f"marker: G - max(R, B) > {args.green}; CPU: {describe()['cpu']}")
print("| moves in | marker px, real / imagined | marker centre, imagined to real (px) | arm centroid, imagined to real (px) |")
print("| ---: | ---: | ---: | ---: |")
for h, r in rows.items():
    if r:
        r = np.asarray(r, float)
        off = f"{np.nanmean(r[:, 3]):.1f}" if np.isfinite(r[:, 3]).any() else "-"
        print(f"| {h} | {r[:, 0].mean():.1f} / {r[:, 1].mean():.1f} | {off} | {r[:, 2].mean():.1f} |")
