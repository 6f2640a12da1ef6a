"""How much does a reach policy's success move between nearby points of one training run, and does an average
of its weights hold the good ones? A probe.

Reach success at the same settings ranges from 0.03 to 0.77 over seeds (`levers/msaa_*`, `future_actions.py`). If
that spread comes from where training happens to stop on a noisy path, success should swing as much between
checkpoints of one run, and an exponential moving average of the weights (Polyak averaging, decay `DECAY` per
update) should sit at the upper end. The probe trains the paper's CNN as `first_frame_context.py` does (the
trainer's augmentation, Adam at 1e-3, uniform batches of 32, one seed) and, at each listed update, rolls out both
the raw policy and its average on the run's 30 evaluation resets with the stop rule p(stop) >= 0.9.

usage: python weight_average.py TASK SEED STEPS [DECAY]     STEPS: comma-separated updates, e.g. 700,900,1077
Reads the quick preset's demonstrations through $CRILX_DATA; prints one JSON line per evaluation.
"""

from __future__ import annotations

import copy
import json
import sys

import numpy as np
import torch
import torch.nn.functional as F
from quick_probe import closed_loop, quick_split

from crilx.eval.success import closed_loop_action
from crilx.frames import uint8_to_float
from crilx.models.policy import CNNPolicy
from crilx.train.augment import AugmentConfig, augment


def evaluate(policy: torch.nn.Module, task: str, x_held: torch.Tensor, y_held: torch.Tensor) -> dict:
    policy.eval()
    with torch.inference_mode():
        acc = float((policy(uint8_to_float(x_held)).argmax(1) == y_held).float().mean())

    @torch.inference_mode()
    def act(env, frame):
        return closed_loop_action(policy(uint8_to_float(torch.from_numpy(np.ascontiguousarray(frame))[None]))[0], 0.9)

    ends = [end for end, _ in closed_loop(task, act)]
    return {"accuracy": round(acc, 3), "success": round(ends.count("success") / len(ends), 3),
            "ends": {e: ends.count(e) for e in ("success", "stop", "cap")}}


def main() -> None:
    task, seed = sys.argv[1], int(sys.argv[2])
    at = sorted(int(s) for s in sys.argv[3].split(","))
    decay = float(sys.argv[4]) if len(sys.argv) > 4 else 0.99
    torch.set_num_threads(1)
    train, held, _, _ = quick_split(task)
    x_train, y_train = torch.from_numpy(np.ascontiguousarray(train.frames)), torch.from_numpy(train.actions)
    x_held, y_held = torch.from_numpy(np.ascontiguousarray(held.frames)), torch.from_numpy(held.actions)
    torch.manual_seed(seed)
    policy = CNNPolicy()
    average = copy.deepcopy(policy)
    opt = torch.optim.Adam(policy.parameters(), lr=1e-3)
    g = torch.Generator().manual_seed(seed)
    for step in range(1, at[-1] + 1):
        policy.train()
        idx = torch.randint(len(x_train), (32,), generator=g)
        loss = F.cross_entropy(policy(augment(uint8_to_float(x_train[idx]), AugmentConfig(), g)), y_train[idx])
        opt.zero_grad(set_to_none=True)
        loss.backward()
        opt.step()
        with torch.no_grad():
            for a, p in zip(average.parameters(), policy.parameters()):
                a.lerp_(p, 1.0 - decay)
        if step in at:
            for name, net in (("raw", policy), ("average", average)):
                print(json.dumps({"task": task, "seed": seed, "step": step, "policy": name, "decay": decay,
                                  **evaluate(net, task, x_held, y_held)}), flush=True)


if __name__ == "__main__":
    main()
