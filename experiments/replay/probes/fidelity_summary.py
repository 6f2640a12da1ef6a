"""Replay fidelity of cril runs, arm by arm: each run's wall minutes, then per stage and replayed task the mean over
the arm's complete runs of task identifiability, action-histogram distance, imagined length (real length) and KID
(x 1e-6), as `results.json` records them (`replay_stats[].fidelity`).

usage: python fidelity_summary.py LABEL=DIR [LABEL=DIR ...]   (DIR: a method folder holding seed=*/results.json)
"""

from __future__ import annotations

import json
import sys
from collections import defaultdict
from pathlib import Path


def summary(label: str, root: Path) -> list[str]:
    runs = [json.loads(p.read_text()) for p in sorted(root.glob("seed=*/results.json"))]
    runs = [r for r in runs if r.get("status") == "complete"]
    if not runs:
        return [f"{label}: no complete run under {root}"]
    walls = [round(r["timings"]["total"] / 60, 1) for r in runs]
    out = [f"{label} ({len(runs)} runs) wall min {walls}"]
    cells: dict[tuple[int, str], list[dict]] = defaultdict(list)
    for r in runs:
        for stage in r["replay_stats"]:
            for task, f in (stage.get("fidelity") or {}).items():
                cells[(int(stage["stage"]), task)].append(f)
    for (stage, task), fs in sorted(cells.items()):
        m = {k: sum(f[k] for f in fs) / len(fs) for k in ("identifiability", "action_tv", "length_mean",
                                                           "real_length_mean", "kid", "episodes")}
        out.append(f"  before task {stage + 1}, replay of task {int(task) + 1}: identifiability {m['identifiability']:.2f}, "
                   f"action TV {m['action_tv']:.2f}, length {m['length_mean']:.1f} (real {m['real_length_mean']:.1f}), "
                   f"KID x1e-6 {m['kid'] * 1e6:.0f}, episodes {m['episodes']:.0f}")
    return out


if __name__ == "__main__":
    if len(sys.argv) < 2 or any("=" not in a for a in sys.argv[1:]):
        sys.exit(__doc__.strip().splitlines()[-1])
    for arg in sys.argv[1:]:
        label, _, path = arg.partition("=")
        print("\n".join(summary(label, Path(path))))
