"""fit() wall time of the replay's two largest trainable parts, NCHW against channels-last nets, at the quick
preset's sizes (the predictor: encdec with the skips, width 32, batch 32, 4 chained steps; the WGAN-GP: width 32,
batch 32, four bias images), one thread, each timed three times interleaved, best kept. What channels-last would
take off the sweep's replay time, beside the policy's 1.14x (policy_layout.py).
usage: python replay_layout.py [STEPS]"""
import time, sys
import torch
from crilx.bench.run import _fake
from crilx.models.registry import PREDICTORS, FRAME_GENERATORS
torch.set_num_threads(1)
cpu = torch.device("cpu")
data = _fake(2000)
steps = int(sys.argv[1]) if len(sys.argv) > 1 else 30

def pred(cl):
    p = PREDICTORS.build("encdec", num_tasks=2, num_actions=7, device=cpu, seed=0, base_channels=32,
                         rollout_steps=4, skips=True)
    if cl: p.net.to(memory_format=torch.channels_last)
    return p, lambda: p.fit(data, steps, 32)

def gan(cl):
    g = FRAME_GENERATORS.build("wgangp", num_tasks=2, device=cpu, seed=0, base_channels=32, task_bias=True, task_bias_modes=4)
    if cl:
        for m in (g.gen, g.critic, g.gen_ema):
            m.to(memory_format=torch.channels_last)
    return g, lambda: g.fit(data.frames, data.frame_task(), steps * 5, 32)

for name, mk in (("predictor encdec+skips w32 b32 k4", pred), ("wgangp w32 b32", gan)):
    runs = {}
    objs = {cl: mk(cl) for cl in (False, True)}
    for cl in (False, True): objs[cl][1]()  # warm
    for _ in range(3):
        for cl in (False, True):
            t = time.perf_counter(); objs[cl][1](); runs.setdefault(cl, []).append(time.perf_counter() - t)
    b0, b1 = min(runs[False]), min(runs[True])
    print(f"{name}: NCHW {b0:.2f}s channels-last {b1:.2f}s -> {b0/b1:.2f}x")
