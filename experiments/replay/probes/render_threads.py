"""Time the 64x64 OSMesa render of a reach episode's frames and hash them (run under different LP_NUM_THREADS)."""
import os, sys, time, hashlib
import numpy as np
from crilx.sim.env import DiscreteEnv, EnvSettings
env = DiscreteEnv(sys.argv[1] if len(sys.argv) > 1 else "reach-v3", EnvSettings(goal_marker=True))
h = hashlib.sha256()
env.reset(3)
rng = np.random.default_rng(0)
frames = []
t_step = 0.0
for i in range(60):
    t = time.perf_counter(); f, _ = env.step(int(rng.integers(0, 6))); t_step += time.perf_counter() - t
    h.update(f.tobytes())
t = time.perf_counter()
for i in range(300):
    f = env.render()
t_r = (time.perf_counter() - t) / 300
print(os.environ.get("LP_NUM_THREADS"), os.environ.get("GALLIUM_DRIVER"), f"render {t_r*1e3:.2f} ms  step+render {t_step/60*1e3:.2f} ms  {h.hexdigest()[:16]}")
