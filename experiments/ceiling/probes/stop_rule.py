# Measured on the runs recorded in experiments/ceiling; usage: python stop_rule.py CHECKPOINT TASK argmax,0.5,0.9
"""Evaluate one checkpoint's policy under stop rules: argmax, p(stop)>=tau, never stop."""
import sys, torch, numpy as np
from concurrent.futures import ProcessPoolExecutor
def work(args):
    ck, task, seeds, tau = args
    import torch
    torch.set_num_threads(1)
    from crilx.sim.env import DiscreteEnv, EnvSettings
    from crilx.experts import step_cap
    from crilx.models.policy import POLICIES
    from crilx.frames import uint8_to_float
    from crilx.sim.rollout import rollout
    from crilx.eval.success import eval_seeds
    st = torch.load(ck, weights_only=False)
    pol = POLICIES.build("cnn"); pol.load_state_dict(st["parts"]["trainer"]["policy"]); pol.eval()
    env = DiscreteEnv(task, EnvSettings(frame_size=64, camera="topview"))
    def act(e, f):
        with torch.no_grad():
            p = pol(uint8_to_float(torch.from_numpy(np.ascontiguousarray(f))[None])).softmax(1)[0]
        if tau is None: return int(p.argmax())
        if p[0] >= tau: return 0
        return int(p[1:].argmax()) + 1
    out=[]
    for s in seeds:
        ep = rollout(env, act, s, step_cap(task))
        d = float(np.linalg.norm(env.tcp - env.unwrapped._target_pos)) if task=="reach-v3" else None
        out.append((ep.end, ep.length, d))
    return out
if __name__ == "__main__":
    ck, task = sys.argv[1], sys.argv[2]
    taus = [None if t=="argmax" else float(t) for t in sys.argv[3].split(",")]
    from crilx.eval.success import eval_seeds
    seeds = eval_seeds(1000, task, 30)
    with ProcessPoolExecutor(2) as ex:
        for tau in taus:
            res = sum(ex.map(work, [(ck, task, seeds[0::2], tau), (ck, task, seeds[1::2], tau)]), [])
            ends = [r[0] for r in res]
            print(task, "tau", tau, "success", ends.count("success")/len(ends), "stop", ends.count("stop"), "cap", ends.count("cap"),
                  "stop dists", [round(r[2],3) for r in res if r[0]=="stop" and r[2] is not None][:10], flush=True)
