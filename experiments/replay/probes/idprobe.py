"""Where replayed and real first frames lie from each task's mean, in reaches, under three feature scalings (V=within, reg, raw)."""
import os, sys, torch, numpy as np
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from load import quick
from crilx.models.wgangp import WGANGP
from crilx.replay.fidelity import features
torch.set_num_threads(1)
x, t, held = quick()
real = {i: features(np.concatenate([x[t == i], held[i]])) for i in range(3)}
pool = np.concatenate(list(real.values())); mu, sd = pool.mean(0), pool.std(0) + 1e-6
import os
if os.environ.get('V')=='within':
    w = np.concatenate([r - r.mean(0) for r in real.values()]).std(0); sd = np.sqrt(w**2 + np.median(w)**2)
if os.environ.get('V')=='raw': sd = np.ones_like(sd)
if os.environ.get('V')=='reg': sd = np.sqrt(pool.std(0)**2 + np.median(pool.std(0))**2)
means = np.stack([((real[i] - mu) / sd).mean(0) for i in range(3)])
rad = [np.sqrt((((real[i]-mu)/sd - means[i])**2).sum(-1)).max() for i in range(3)]
def ratio(f, i):
    z = (f - mu) / sd; d = np.sqrt(((z[:, None] - means[None])**2).sum(-1))
    return d.argmin(1), d[:, i] / rad[i]
rng = np.random.default_rng(0)
noise = features(rng.integers(0, 256, (64, 64, 64, 3), dtype=np.uint8))
for name, kw, steps in [("bias", {"task_bias": True}, 200), ("base", {}, 200)]:
    g = WGANGP(3, "cpu", 0, base_channels=32, **kw); g.fit(x, t, steps, 32)
    for i in range(3):
        nn, r = ratio(features(g.sample(64, i)), i)
        print(name, i, "nearest==task", (nn == i).mean(), "dist/radius median", np.median(r).round(2), "max", r.max().round(2))
for i in range(3):
    nn, r = ratio(noise, i); print("noise", i, (nn == i).mean(), np.median(r).round(2))
    other = real[(i + 1) % 3]; nn, r = ratio(other, i); print("other task real", i, (nn == i).mean(), np.median(r).round(2))
