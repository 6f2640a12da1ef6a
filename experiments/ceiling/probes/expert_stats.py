import sys, numpy as np
from crilx.sim.env import DiscreteEnv, EnvSettings
from crilx.experts import make_expert, step_cap
from crilx.experts.base import run_expert
task = sys.argv[1]; n = int(sys.argv[2]) if len(sys.argv)>2 else 60
env = DiscreteEnv(task, EnvSettings(frame_size=64, camera="topview"), render=False)
ex = make_expert(task)
eps = [run_expert(env, ex, 20000+s) for s in range(n)]
L = [e.length for e in eps]
print(task, "succ", np.mean([e.success for e in eps]), "len", np.mean(L), min(L), max(L), "cap", step_cap(task))
acts = np.concatenate([e.actions for e in eps]); print("action hist", np.bincount(acts, minlength=7)/len(acts))
