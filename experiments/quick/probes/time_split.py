"""Where a sweep's wall time goes: per method, the mean minutes of policy training, replay-model training
(generators and predictors), evaluation (closed-loop episodes, forgetting-curve points, held-out accuracy) and the
rest, read through the report's own loader (`crilx.report.collect`), with the sum over all runs and that sum at two
runs a time. `python experiments/quick/probes/time_split.py experiments/quick/runs`."""
import sys
from collections import defaultdict

from crilx.report.collect import find_results, load_run

COLS = ("policy", "replay models", "evaluation", "rest", "wall")
rows = defaultdict(list)
for path in find_results(sys.argv[1]):
    run = load_run(path)
    if not run.complete:
        continue
    s = run.spent
    split = {"policy": sum(st["policy_seconds"] for st in s["stages"]),
             "replay models": sum(m["seconds"] for m in s.get("models", {}).values()),
             "evaluation": run.eval_seconds or 0.0, "wall": s["wall_seconds"]}
    split["rest"] = split["wall"] - split["policy"] - split["replay models"] - split["evaluation"]
    rows[run.method].append(split)
total = {c: sum(r[c] for runs in rows.values() for r in runs) / 60 for c in COLS}
print("| method | runs | " + " | ".join(f"{c} (min)" for c in COLS) + " |")
print("| --- | ---: | " + " | ".join("---:" for _ in COLS) + " |")
for m, runs in rows.items():
    print(f"| {m} | {len(runs)} | " + " | ".join(f"{sum(r[c] for r in runs) / len(runs) / 60:.1f}" for c in COLS) + " |")
print(f"| all runs, summed | {sum(map(len, rows.values()))} | " + " | ".join(f"{total[c]:.0f}" for c in COLS) + " |")
print("\nshares of the summed wall time: " + ", ".join(f"{c} {total[c] / total['wall']:.2f}" for c in COLS[:-1]))
print(f"summed wall time / 2 (two runs at a time): {total['wall'] / 2:.0f} min")
