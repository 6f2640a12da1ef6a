"""Does learning to predict the next K moves make a policy read how far its target is? A side-by-side probe.

A reach policy's level legs end on a switch of axis, and that switch is one frame in twelve: per-step
cross-entropy barely pays for getting it right, and the trained policy makes about twelve moves per leg wherever
the goal is (`reach_failures.py`). A policy that must also name the moves K steps ahead (action chunking, used only
as an extra loss here: the policy still acts on its one current move) is paid for knowing, on each of a leg's last
K frames, how many moves are left, which is the gripper's distance to the goal in the frame.

The probe trains the paper's CNN the way `first_frame_context.py` does (the trainer's augmentation, Adam at 1e-3,
uniform batches of 32, the quick preset's 30 epochs, one seed), with its last layer widened to 7 x (1 + K) logits:
the current move's (the policy's output, trained and evaluated as always) and the expert's moves 1..K steps later
in the same demonstration (no target past its end). Loss: the current move's cross-entropy plus `WEIGHT` times the
mean over the later moves. K = 0 is the paper's policy. Rolled out on the run's 30 evaluation resets with the stop
rule p(stop) >= 0.9.

usage: python future_actions.py TASK K [SEED] [WEIGHT] [EPOCHS]
Reads the quick preset's demonstrations through $CRILX_DATA; prints one JSON line.
"""

from __future__ import annotations

import json
import sys
import time

import numpy as np
import torch
import torch.nn.functional as F
from quick_probe import closed_loop, quick_split

from crilx.eval.success import closed_loop_action
from crilx.frames import uint8_to_float
from crilx.models.policy import CNNPolicy
from crilx.sim.actions import NUM_ACTIONS
from crilx.train.augment import AugmentConfig, augment
from crilx.trajectories import Trajectories

IGNORE = -100


def future_targets(t: Trajectories, k: int) -> torch.Tensor:
    """(N, 1 + k) int64: each frame's action and the actions 1..k frames later in its episode (IGNORE past its end)."""
    n = len(t.actions)
    idx = np.arange(n)[:, None] + np.arange(k + 1)[None]
    end = np.repeat(t.episode_ends, t.lengths)[:, None]
    out = np.where(idx < end, t.actions[np.minimum(idx, n - 1)], IGNORE)
    return torch.from_numpy(out.astype(np.int64))


def main() -> None:
    task, k = sys.argv[1], int(sys.argv[2])
    seed = int(sys.argv[3]) if len(sys.argv) > 3 else 0
    weight = float(sys.argv[4]) if len(sys.argv) > 4 else 1.0
    epochs = float(sys.argv[5]) if len(sys.argv) > 5 else 30.0
    torch.set_num_threads(1)
    train, held, _, _ = quick_split(task)
    x_train, y_train = torch.from_numpy(np.ascontiguousarray(train.frames)), future_targets(train, k)
    x_held, y_held = torch.from_numpy(np.ascontiguousarray(held.frames)), torch.from_numpy(held.actions)
    torch.manual_seed(seed)
    policy = CNNPolicy(num_actions=NUM_ACTIONS * (1 + k))
    opt = torch.optim.Adam(policy.parameters(), lr=1e-3)
    g = torch.Generator().manual_seed(seed)
    steps = int(round(epochs * len(x_train) / 32))
    t0 = time.time()
    policy.train()
    for _ in range(steps):
        idx = torch.randint(len(x_train), (32,), generator=g)
        logits = policy(augment(uint8_to_float(x_train[idx]), AugmentConfig(), g)).view(32, 1 + k, NUM_ACTIONS)
        target = y_train[idx]
        loss = F.cross_entropy(logits[:, 0], target[:, 0])
        if k:
            loss = loss + weight * F.cross_entropy(logits[:, 1:].reshape(-1, NUM_ACTIONS), target[:, 1:].reshape(-1),
                                                   ignore_index=IGNORE)
        opt.zero_grad(set_to_none=True)
        loss.backward()
        opt.step()
    train_s = time.time() - t0
    policy.eval()

    def now(x: torch.Tensor) -> torch.Tensor:
        return policy(x)[:, :NUM_ACTIONS]

    with torch.inference_mode():
        acc = float((now(uint8_to_float(x_held)).argmax(1) == y_held).float().mean())

    @torch.inference_mode()
    def act(env, frame):
        return closed_loop_action(now(uint8_to_float(torch.from_numpy(np.ascontiguousarray(frame))[None]))[0], 0.9)

    ends = [end for end, _ in closed_loop(task, act)]
    print(json.dumps({"task": task, "k": k, "weight": weight, "epochs": epochs, "seed": seed, "steps": steps,
                      "train_s": round(train_s, 1), "accuracy": round(acc, 3),
                      "success": round(ends.count("success") / len(ends), 3),
                      "ends": {e: ends.count(e) for e in ("success", "stop", "cap")}}))


if __name__ == "__main__":
    main()
