import sys, torch, numpy as np, imageio.v2 as imageio
from crilx.sim.env import DiscreteEnv, EnvSettings
from crilx.models.policy import POLICIES
from crilx.frames import uint8_to_float
from crilx.sim.actions import NAMES
from crilx.eval.success import eval_seeds
ck = sys.argv[1]
st = torch.load(ck, weights_only=False)
pol = POLICIES.build("cnn"); pol.load_state_dict(st["parts"]["trainer"]["policy"]); pol.eval()
env = DiscreteEnv("reach-v3", EnvSettings(frame_size=64, camera="topview"))
imgs=[]
for s in eval_seeds(1000, "reach-v3", 30)[:12]:
    f = env.reset(s); g = env.unwrapped._target_pos.copy(); acts=[]
    for t in range(80):
        with torch.no_grad(): lg = pol(uint8_to_float(torch.from_numpy(f)[None]))[0]
        from crilx.eval.success import closed_loop_action; a = closed_loop_action(lg, 0.9)
        acts.append(a)
        if a==0: break
        f, ok = env.step(a)
        if ok: break
    err = env.tcp - g
    from collections import Counter
    print(ok, len(acts), "goal", np.round(g,3), "err", np.round(err,3), Counter(NAMES[a] for a in acts))
    if not ok: imgs.append(f)
imageio.imwrite("reach_fail.png", np.concatenate(imgs[:6],1).repeat(4,0).repeat(4,1))
