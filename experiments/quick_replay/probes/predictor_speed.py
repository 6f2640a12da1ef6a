"""The quick preset's predictor step against the machine's limit, and what torch.compile and channels-last make of it.

The preset's predictor (encdec, width 32, U-Net skips, 4 chained predictions; `conf/preset/quick.yaml`) on the
bench's fake data: milliseconds a fit step at batch 32, its FLOPs counted by `torch.utils.flop_counter`, and the
rate they give, beside one chained step alone (rollout 1); then the same step (4 chained forwards at batch 8, the
loss, backward and Adam) eager, channels-last, compiled (`torch.compile`, inductor) and both, best of three runs of
20 steps after two warm-up steps (the compile time in them). Compare the GFLOP/s with `make bench`'s conv limit.

    python experiments/quick_replay/probes/predictor_speed.py        (one torch thread)
"""
import time

import torch

from crilx.bench.run import _fake, _flops, _rate
from crilx.machine import describe
from crilx.models.registry import PREDICTORS

torch.set_num_threads(1)
CPU = torch.device("cpu")


def build(rollout: int):
    return PREDICTORS.build("encdec", num_tasks=2, num_actions=7, device=CPU, seed=0, base_channels=32, skips=True,
                            rollout_steps=rollout)


def fit_rate(k: int, data) -> str:
    pred = build(k)
    pred.fit(data, 3, 32)
    flops = _flops(lambda: pred.fit(data, 1, 32))
    dt = 1 / _rate(60, lambda: pred.fit(data, 60, 32))  # seconds a step
    return f"fit, rollout {k}: {dt * 1000:.1f} ms a step, {flops / 1e9:.2f} GFLOP a step, {flops / dt / 1e9:.1f} GFLOP/s"


def step_time(mode: str) -> str:
    pred = build(4)
    net = pred.net
    x = torch.rand(8, 3, 64, 64) * 2 - 1
    if "channels-last" in mode:
        net, x = net.to(memory_format=torch.channels_last), x.contiguous(memory_format=torch.channels_last)
    if "compiled" in mode:
        net = torch.compile(net)
    ys = [torch.rand(8, 3, 64, 64) * 2 - 1 for _ in range(4)]
    a, task = torch.randint(0, 7, (8,)), torch.randint(0, 2, (8,))

    def step() -> None:
        pred.opt.zero_grad(set_to_none=True)
        s, loss = x, 0.0
        for y in ys:
            s = net(s, a, task)
            loss = loss + (s - y).pow(2).mean() / 4
        loss.backward()
        pred.opt.step()

    t0 = time.perf_counter()
    step(), step()
    warm = time.perf_counter() - t0
    best = float("inf")
    for _ in range(3):
        t0 = time.perf_counter()
        for _ in range(20):
            step()
        best = min(best, (time.perf_counter() - t0) / 20)
    return f"{mode}: {best * 1000:.1f} ms a step (the first two steps {warm:.1f} s)"


print(f"CPU: {describe()['cpu']}, one thread\n")
fake = _fake(2000)
for k in (4, 1):
    print(fit_rate(k, fake))
print()
for mode in ("eager", "channels-last", "compiled", "compiled + channels-last"):
    print(step_time(mode))
