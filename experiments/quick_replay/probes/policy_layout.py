"""Policy training throughput in fp32, NCHW against channels-last (`train.channels_last`), at the quick preset's batch
of 32 on one thread: the model step alone (`crilx.bench`'s `bench_policy_precision`) and the whole trainer step
(augmentation, sampling, the optimiser), each timed three times, interleaved, best kept. What channels-last would
take off the sweep's policy time.
usage: python policy_layout.py [STEPS]"""
import sys
import time

import torch

from crilx.bench.run import _fake, bench_policy_precision
from crilx.models.policy import CNNPolicy
from crilx.train.augment import AugmentConfig
from crilx.train.policy_trainer import PolicyTrainer

torch.set_num_threads(1)
steps = int(sys.argv[1]) if len(sys.argv) > 1 else 40
cpu = torch.device("cpu")
data = _fake(2000)
trainers = {}
for name, cl in (("fp32 NCHW", False), ("fp32 channels-last", True)):
    torch.manual_seed(0)
    trainers[name] = PolicyTrainer(CNNPolicy(), 1e-3, AugmentConfig(), cpu, seed=0, channels_last=cl)
    trainers[name].fit(data, 3, 32)
model = {"fp32 NCHW": [], "fp32 channels-last": []}
trainer = {"fp32 NCHW": [], "fp32 channels-last": []}
for _ in range(3):
    rows = bench_policy_precision(steps, 32, cpu)["rows"]
    model["fp32 NCHW"].append(rows["fp32"]["model_samples_s"])
    model["fp32 channels-last"].append(rows["channels_last"]["model_samples_s"])
    for name, t in trainers.items():
        t0 = time.perf_counter()
        t.fit(data, steps, 32)
        trainer[name].append(steps * 32 / (time.perf_counter() - t0))
for name in trainers:
    m, p = max(model[name]), max(trainer[name])
    print(f"{name}: model {m:.0f} samples/s ({m / max(model['fp32 NCHW']):.2f}x), trainer {p:.0f} samples/s "
          f"({p / max(trainer['fp32 NCHW']):.2f}x) (best of 3, {steps} steps of batch 32)")
