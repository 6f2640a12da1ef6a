"""Would a policy that also sees its episode's first frame find the reach goal? A side-by-side probe.

The reach goal's dot is hidden under the gripper for the last 11.7 cm of the level legs (`reach_dot.py`), so a
policy that sees only the current frame must guess from the arm's pose where the dot was. In the first frame the
arm is in its start pose and the dot is in view. This probe trains two policies the same way, in one loop of its
own (`Trajectories` holds three-channel frames only, so `PolicyTrainer` cannot take the stacked input): the
trainer's augmentation, Adam at 1e-3, uniform batches of 32 (one task, so the same as the trainer's balanced
sampler), the quick preset's 30 epochs, the same seed. One policy sees the frame alone (the paper's CNN), the
other the frame stacked with its episode's first frame (the same CNN with six input channels). Both are rolled
out on the run's 30 evaluation resets with the stop rule p(stop) >= 0.9.

usage: python first_frame_context.py TASK VARIANT [EPOCHS] [SEED]     VARIANT: frame | context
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
from crilx.train.augment import AugmentConfig, augment
from crilx.trajectories import Trajectories


class ContextCNN(CNNPolicy):
    """The paper's CNN over the current frame and the episode's first frame, stacked as six channels."""

    extra_channels = 3


def inputs(t: Trajectories, context: bool) -> torch.Tensor:
    """(N, 64, 64, C) uint8: each frame, stacked with its episode's first frame when `context`."""
    x = torch.from_numpy(np.ascontiguousarray(t.frames))
    return torch.cat([x, x[np.repeat(t.episode_starts, t.lengths)]], -1) if context else x


def main() -> None:
    task, variant = sys.argv[1], sys.argv[2]
    epochs = float(sys.argv[3]) if len(sys.argv) > 3 else 30.0
    seed = int(sys.argv[4]) if len(sys.argv) > 4 else 0
    context = {"frame": False, "context": True}[variant]
    torch.set_num_threads(1)
    train, held, _, _ = quick_split(task)
    x_train, y_train = inputs(train, context), torch.from_numpy(train.actions)
    x_held, y_held = inputs(held, context), torch.from_numpy(held.actions)
    torch.manual_seed(seed)
    policy = ContextCNN() if context else CNNPolicy()
    opt = torch.optim.Adam(policy.parameters(), lr=1e-3)
    g = torch.Generator().manual_seed(seed)
    steps = int(round(epochs * len(x_train) / 32))
    t0 = time.time()
    policy.train()
    for _ in range(steps):
        idx = torch.randint(len(x_train), (32,), generator=g)
        loss = F.cross_entropy(policy(augment(uint8_to_float(x_train[idx]), AugmentConfig(), g)), y_train[idx])
        opt.zero_grad(set_to_none=True)
        loss.backward()
        opt.step()
    train_s = time.time() - t0
    policy.eval()
    with torch.inference_mode():
        acc = float((policy(uint8_to_float(x_held)).argmax(1) == y_held).float().mean())
    first: list[torch.Tensor] = []

    @torch.inference_mode()
    def act(env, frame):
        x = uint8_to_float(torch.from_numpy(np.ascontiguousarray(frame))[None])
        if not first:
            first.append(x)
        return closed_loop_action(policy(torch.cat([x, first[0]], 1) if context else x)[0], 0.9)

    ends = []
    for end, _ in closed_loop(task, act):
        ends.append(end)
        first.clear()
    print(json.dumps({"task": task, "variant": variant, "epochs": epochs, "seed": seed, "steps": steps,
                      "train_s": round(train_s, 1), "accuracy": round(acc, 3),
                      "success": ends.count("success") / len(ends),
                      "ends": {k: ends.count(k) for k in ("success", "stop", "cap")}}))


if __name__ == "__main__":
    main()
