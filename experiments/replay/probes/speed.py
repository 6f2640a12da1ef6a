"""WGAN-GP critic steps per second on the quick first frames. Usage: speed.py THREADS WIDTH BATCH."""
import os, sys, time, torch, numpy as np
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from load import quick
from crilx.models.wgangp import WGANGP
th = int(sys.argv[1]); width = int(sys.argv[2]); bs = int(sys.argv[3])
torch.set_num_threads(th)
x, t, _ = quick()
g = WGANGP(3, "cpu", 0, base_channels=width)
g.fit(x, t, 5, bs)
t0 = time.time(); s = g.fit(x, t, 20, bs); dt = time.time() - t0
print(f"threads {th} width {width} batch {bs}: {20/dt:.2f} critic steps/s, {20*bs/dt:.1f} samples/s", s.get("critic_samples_per_s"))
