"""Runs of a fresh sweep (with the fit cache) against the committed record: same figures? what did each spend?"""
import json, sys, glob
from pathlib import Path
new_root, rec_root = Path(sys.argv[1]), Path(sys.argv[2])
keys = ["accuracy", "success", "curve", "replay_stats", "rollouts"]
tot = 0.0
for p in sorted(new_root.glob("*/seed=*/results.json")):
    m, s = p.parts[-3], p.parts[-2]
    a = json.loads(p.read_text())
    if a.get("status") != "complete":
        continue
    r = rec_root / m / s / "results.json"
    same = "no record"
    if r.exists():
        b = json.loads(r.read_text())
        diff = [k for k in keys if json.dumps(a.get(k), sort_keys=True) != json.dumps(b.get(k), sort_keys=True)]
        same = "identical" if not diff else "differs: " + ",".join(diff)
        same += "" if a["config_digest"] == b["config_digest"] else " (other digest)"
    st = a["spent"]["stages"]
    reused = ["P" if x.get("policy_reused") else "p" for x in st]
    models = ["".join(k[0].upper() if v.get("reused") else k[0] for k, v in x["models"].items()) for x in st]
    w = a["spent"]["wall_seconds"] / 60
    tot += w
    print(f"{m:10s} {s}  wall {w:5.1f} min  stages {' '.join(r_ + m_ for r_, m_ in zip(reused, models))}  {same}")
print(f"summed run walls {tot:.1f} min, half of it {tot/2:.1f} min")
