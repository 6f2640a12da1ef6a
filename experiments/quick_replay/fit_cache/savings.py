"""What the fit cache saved in a sweep: per seed, the summed run walls, and the making time of every loaded fit
(read from the run that made it: same seed, the stage's fit not loaded), i.e. the walls without the cache."""
import json, sys
from collections import defaultdict
from pathlib import Path
root = Path(sys.argv[1])
runs = defaultdict(dict)
for p in sorted(root.glob("*/seed=*/results.json")):
    d = json.loads(p.read_text())
    runs[d["seed"]][d["method"]] = d
for seed, by in sorted(runs.items()):
    made_policy = None
    for m, d in by.items():
        st, ts = d["spent"]["stages"], d["timings"]["stages"]
        if not d["offline"] and not st[0].get("policy_reused"):
            made_policy = st[0]["policy_seconds"] + ts[0].get("eval_curve", 0.0)
    wall = saved = 0.0
    for m, d in sorted(by.items()):
        s = 0.0
        for st in d["spent"]["stages"]:
            if st.get("policy_reused"):
                s += made_policy or 0.0
            for v in st["models"].values():
                if v.get("reused"):
                    s += v["made_seconds"] - v["seconds"]
        w = d["spent"]["wall_seconds"]
        wall += w; saved += s
        print(f"seed {seed} {m:10s} {d['status']:8s} wall {w/60:5.1f} min, loaded fits' making {s/60:4.1f} min")
    print(f"seed {seed}: {len(by)} runs, walls {wall/60:.1f} run-min, {(wall+saved)/60:.1f} without the cache "
          f"(saved {saved/60:.1f}); at two runs a time {wall/120:.1f} against {(wall+saved)/120:.1f} min")
