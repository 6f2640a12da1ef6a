"""Single-task runs of one task, arm by arm: successes pooled over seeds with their Wilson interval, per seed, the
held-out accuracy, the episode end reasons and the CPU the runs name. The table behind the goal-marker section of `../README.md`.

usage: python arms.py TASK LABEL=DIR [LABEL=DIR ...]   (DIR: a crilx-ceiling out_root or a recorded folder)
"""

from __future__ import annotations

import sys
from collections import Counter
from pathlib import Path

from crilx.report.collect import collect
from crilx.report.intervals import wilson


def arm(task: str, root: Path) -> str:
    runs = [r for r in collect(root).runs if r.complete and r.tasks == (task,) and r.final_episodes]
    if not runs:
        return f"| no complete {task} run under {root} | | | | | |"
    ends: Counter[str] = Counter()
    per_seed = []
    for r in runs:
        e = r.final_episodes[0][0]
        ends.update(e)
        per_seed.append(sum(x == "success" for x in e))
    n = sum(ends.values())
    k = ends["success"]
    lo, hi = wilson(k, n) or (0.0, 0.0)
    acc = sum(r.accuracy[-1][0] for r in runs) / len(runs)
    seeds = ",".join(str(r.seed) for r in runs)
    cpus = " / ".join(sorted({r.cpu or "unknown" for r in runs}))
    return (f"| {seeds} | {k} / {n} ({k / n:.2f}) [{lo:.2f}, {hi:.2f}] | {', '.join(map(str, per_seed))} | {acc:.3f} "
            f"| {ends['success']}/{ends['stop']}/{ends['cap']} | {cpus} |")


if __name__ == "__main__":
    task, arms = sys.argv[1], sys.argv[2:]
    if not arms:
        raise SystemExit(__doc__.strip().splitlines()[-1])
    print("| arm | seeds | successes / episodes [95%] | successes a seed | accuracy | ends s/stop/cap | CPU |")
    print("| --- | ---: | ---: | ---: | ---: | ---: | --- |")
    for spec in arms:
        label, _, path = spec.partition("=")
        print(f"| {label} " + arm(task, Path(path)))
