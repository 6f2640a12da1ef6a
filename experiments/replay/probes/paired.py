"""Two arms of a side by side, seed by seed: final success and accuracy of each seed both arms ran, and the mean
paired difference (B - A) with its 95% t interval over seeds, read through the report's own loader.

    python experiments/replay/probes/paired.py A=DIR B=DIR

Each DIR holds runs (`*/seed=*/results.json`, complete ones only); DIR1+DIR2 pools the seeds of several (a seed in
two of them is refused).
"""
import sys
from pathlib import Path

import numpy as np

from crilx.report.collect import find_results, load_run
from crilx.report.intervals import mean_interval
from crilx.report.readouts import final_average

arms = []
for arg in sys.argv[1:3]:
    label, _, root = arg.rpartition("=")
    runs = {}
    for part in root.split("+"):
        for r in (load_run(p) for p in find_results(Path(part))):
            if r.complete:
                if r.seed in runs:
                    sys.exit(f"{label}: seed {r.seed} is in more than one of {root}")
                runs[r.seed] = r
    arms.append((label, runs))
(a, ra), (b, rb) = arms
seeds = sorted(set(ra) & set(rb))
print(f"| metric | seed: {a} -> {b} | mean {a} | mean {b} | paired {b} - {a} [95% t] |")
print("| --- | --- | ---: | ---: | ---: |")
for metric in ("success", "accuracy"):
    x = np.array([final_average(ra[s], metric) for s in seeds])
    y = np.array([final_average(rb[s], metric) for s in seeds])
    mean, lo, hi = mean_interval(y - x, lo=-1.0, hi=1.0) or (float((y - x).mean()), float("nan"), float("nan"))
    pairs = ", ".join(f"{s}: {u:.2f} -> {v:.2f}" for s, u, v in zip(seeds, x, y, strict=True))
    print(f"| {metric} | {pairs} | {x.mean():.3f} | {y.mean():.3f} | {mean:+.3f} [{lo:+.3f}, {hi:+.3f}] |")
