"""Train a WGAN-GP on the quick preset's first frames; KID and identifiability of samples vs real first frames."""
import os, sys, time, json, torch, numpy as np
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from load import quick
from crilx.models.wgangp import WGANGP
from crilx.replay.fidelity import features, kid, identifiability, variety
from crilx.replay.diagnostics import first_frame_grid
name = sys.argv[1]; kw = json.loads(sys.argv[2]); checkpoints = [int(c) for c in sys.argv[3].split(",")]
torch.set_num_threads(1)
x, t, held = quick()
real = {i: features(np.concatenate([x[t == i], held[i]])) for i in range(3)}
floor = {i: kid(features(x[t == i]), features(held[i])) for i in range(3)}
g = WGANGP(3, "cpu", 0, **kw)
done, t0, rows = 0, time.time(), []
for c in checkpoints:
    g.fit(x, t, c - done, 32); done = c
    row = {"steps": c, "s": round(time.time() - t0, 1)}
    grids = {}
    for i in range(3):
        s = g.sample(64, i); grids[f"task{i}"] = s
        f = features(s)
        row[f"kid{i}"] = float("%.3g" % kid(f, real[i])); row[f"id{i}"] = round(identifiability(f, i, real), 2)
        row[f"variety{i}"] = round(variety(s, np.concatenate([x[t == i], held[i]])), 3)
    first_frame_grid(os.path.join(os.environ.get("OUT", "."), f"{name}_{c}.png"), {k: v[:8] for k, v in grids.items()})
    print(name, row, flush=True)
print(name, "floor kid train vs heldout", {k: float("%.3g" % v) for k, v in floor.items()})
