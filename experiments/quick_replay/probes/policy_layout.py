"""Policy training throughput in fp32, NCHW against channels-last (`train.channels_last`), at the quick preset's batch
of 32 on one thread: the model step alone (crilx.bench) and the whole trainer step (augmentation, sampling, the
optimiser), each arm timed three times, interleaved. What channels-last would take off the sweep's policy time.
usage: python policy_layout.py [STEPS]"""
import sys
import time

import torch

from crilx.bench.run import _fake, _policy_model_rate
from crilx.models.policy import CNNPolicy
from crilx.train.augment import AugmentConfig
from crilx.train.policy_trainer import PolicyTrainer

torch.set_num_threads(1)
steps = int(sys.argv[1]) if len(sys.argv) > 1 else 40
data = _fake(2000)
trainers = {}
for name, cl in (("fp32 NCHW", False), ("fp32 channels-last", True)):
    torch.manual_seed(0)
    t = PolicyTrainer(CNNPolicy(), 1e-3, AugmentConfig(), torch.device("cpu"), seed=0, channels_last=cl)
    t.fit(data, 3, 32)
    trainers[name] = t
rates = {n: {"model": [], "pipeline": []} for n in trainers}
for _ in range(3):
    for name, t in trainers.items():
        rates[name]["model"].append(_policy_model_rate(t, steps, 32, torch.device("cpu")))
        t0 = time.perf_counter()
        t.fit(data, steps, 32)
        rates[name]["pipeline"].append(steps * 32 / (time.perf_counter() - t0))
base = {k: max(v) for k, v in rates["fp32 NCHW"].items()}
for name, r in rates.items():
    print(f"{name}: model {max(r['model']):.0f} samples/s ({max(r['model']) / base['model']:.2f}x), "
          f"trainer {max(r['pipeline']):.0f} samples/s ({max(r['pipeline']) / base['pipeline']:.2f}x) "
          f"(best of 3, {steps} steps of batch 32)")
