"""Peak RSS of one predictor fit on a replay-sized Trajectories (1,000 episodes of 60 random frames, 0.74 GB uint8).

Usage: python fit_memory_probe.py new|old. "old" makes the copies the fit used to make (every source and target
frame), "new" runs the fit as it is now, gathering each batch from the stored frames by index.
"""
import resource, sys, numpy as np, torch
from crilx.models.registry import PREDICTORS
from crilx.trajectories import Trajectories
torch.set_num_threads(1)
rng = np.random.default_rng(0)
eps = [(rng.integers(0, 255, (60, 64, 64, 3), dtype=np.uint8), rng.integers(0, 7, 60)) for _ in range(1000)]
t = Trajectories.from_episodes(eps, [i % 3 for i in range(1000)]); del eps
base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e6
p = PREDICTORS.build("encdec", num_tasks=3, num_actions=7, device="cpu", seed=0, base_channels=8, rollout_steps=4)
if sys.argv[1] == "new":
    p.fit(t, 2, 32)
else:  # what the fit held before: every source and target frame copied
    src, dst, a = t.transitions(); x, y = t.frames[src], t.frames[dst]
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e6
print(f"{sys.argv[1]}: data {t.frames.nbytes/1e9:.2f} GB, peak RSS before fit {base:.2f} GB, after {peak:.2f} GB (+{peak-base:.2f})")
