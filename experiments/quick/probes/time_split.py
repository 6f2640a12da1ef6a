"""Where a sweep's wall time goes: per method, the mean minutes of policy training, replay-model training
(generators and predictors), replay generation, evaluation (closed-loop episodes, forgetting-curve points, held-out
accuracy) and the rest, from the runs' own timings, with the sum over all runs and the elapsed time at two runs a
time. `python experiments/quick/probes/time_split.py experiments/quick/runs`."""
import json
import sys
from collections import defaultdict
from pathlib import Path

PARTS = {"policy": ("policy_train",), "replay models": ("replay_update",),
         "replay generation": ("replay_generate", "replay_fidelity"),
         "evaluation": ("eval_success", "eval_curve", "eval_accuracy")}

rows = defaultdict(list)
for p in sorted(Path(sys.argv[1]).glob("*/seed=*/results.json")):
    r = json.loads(p.read_text())
    if r.get("status") != "complete":
        continue
    t, wall = r["timings"], r["spent"]["wall_seconds"]
    split = {k: sum(t.get(x, 0.0) for x in keys) for k, keys in PARTS.items()}
    split["rest"] = wall - sum(split.values())
    split["wall"] = wall
    rows[r["method"]].append(split)
cols = [*PARTS, "rest", "wall"]
print("| method | runs | " + " | ".join(f"{c} (min)" for c in cols) + " |")
print("| --- | ---: | " + " | ".join("---:" for _ in cols) + " |")
total = defaultdict(float)
for m, runs in rows.items():
    mean = {c: sum(r[c] for r in runs) / len(runs) / 60 for c in cols}
    for c in cols:
        total[c] += sum(r[c] for r in runs) / 60
    print(f"| {m} | {len(runs)} | " + " | ".join(f"{mean[c]:.1f}" for c in cols) + " |")
n = sum(len(v) for v in rows.values())
print(f"| all runs, summed | {n} | " + " | ".join(f"{total[c]:.0f}" for c in cols) + " |")
print(f"\nshares of the summed wall time: " + ", ".join(f"{c} {total[c] / total['wall']:.2f}" for c in cols[:-1]))
print(f"summed wall time / 2 (two runs at a time): {total['wall'] / 2:.0f} min")
