"""The next-frame predictor on reach: open-loop error at 1, 5 and 20 steps against copying. Usage: pred.py LR STEPS,... [JSON options]."""
import os, sys, json, glob, time, torch, numpy as np
from crilx.trajectories import Trajectories
from crilx.models.registry import PREDICTORS
torch.set_num_threads(1)
lr = float(sys.argv[1]); steps = [int(s) for s in sys.argv[2].split(",")]; extra = json.loads(sys.argv[3]) if len(sys.argv) > 3 else {}
def load(task):
    for k in glob.glob(os.path.join(os.environ.get("CRILX_DATA", "data"), task, "*/")):
        m = json.load(open(k + "manifest.json"))
        if m["spec"]["episodes"] == 25:
            f = np.load(k + "frames.npy"); a = np.load(k + "actions.npy"); e = np.load(k + "episode_ends.npy")
            s = np.r_[0, e[:-1]]
            return [(f[s[i]:e[i]], a[s[i]:e[i]]) for i in range(len(e))]
eps = load("reach-v3")
train = Trajectories.from_episodes(eps[:20], 0); held = Trajectories.from_episodes(eps[20:], 0)
p = PREDICTORS.build("encdec", num_tasks=3, device="cpu", seed=7, num_actions=7, base_channels=32, code_dim=64, embed_dim=64, residual=True, lr=lr, **extra)
done = 0; t0 = time.time()
for s in steps:
    r = p.fit(train, s - done, 32); done = s
    e = p.open_loop_error(held)
    print(f"lr {lr} {extra} steps {s} ({time.time()-t0:.0f}s) train mse {r['mse']:.4f} copy {r['copy_mse']:.4f} | open-loop mse@1 {e['mse@1']:.5f} @5 {e['mse@5']:.5f} @20 {e['mse@20']:.5f} copy@20 {e['copy_mse@20']:.5f}", flush=True)
