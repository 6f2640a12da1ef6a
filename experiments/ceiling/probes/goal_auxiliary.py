"""Does a reach policy that must also say where the goal is (from the same frame) turn that into the right moves?
A side-by-side probe of an auxiliary localisation loss.

The averaged reach policy replays two paths, one per side of the arm (`../README.md`, "Three reach plans
again"): it reads which side the 2x2-pixel dot is on, not where it is. Cross-entropy on the moves pays for the
dot's position only through the one frame in twelve where a leg ends. This probe adds a second output to the
paper's CNN, read from the same last hidden layer as the moves: the goal's position and its offset from the
gripper, (goal, goal - tcp) in x, y, z, in decimetres, standardised over the training frames and regressed with a squared error of weight `WEIGHT`. Every
training frame then pays for localising the dot. The targets come from the simulator (each demonstration is
replayed from its reset seed with rendering off, and the gripper's position read before each move): privileged
information used only as a training loss; the policy still acts on the frame alone.

Everything else is the quick preset's single-task run: the trainer's augmentation (held fixed for the targets,
which random erasing does not move), Adam at 1e-3, uniform batches of 32, 30 epochs, and the moving average of
the weights (decay 0.99, `train.weight_average`) as the evaluated policy; rolled out on the run's 30 evaluation
resets with the stop rule p(stop) >= 0.9. WEIGHT = 0 is the paper's policy with averaged weights.

With INPUT `context` the policy also sees the episode's first frame, stacked as six channels
(`first_frame_context.py`): the dot is in view there when the gripper covers it in the current frame.

usage: python goal_auxiliary.py TASK WEIGHT [SEED] [EPOCHS] [INPUT: frame | context]
Reads the quick preset's demonstrations through $CRILX_DATA; prints one JSON line (the held-out goal error too).
"""

from __future__ import annotations

import json
import sys
import time

import numpy as np
import torch
import torch.nn.functional as F
from first_frame_context import ContextCNN, inputs
from quick_probe import closed_loop, quick_split

from crilx.eval.success import closed_loop_action
from crilx.frames import uint8_to_float
from crilx.models.policy import CNNPolicy
from crilx.sim.actions import NUM_ACTIONS
from crilx.sim.env import DiscreteEnv
from crilx.train.augment import AugmentConfig, augment
from crilx.trajectories import Trajectories

TARGETS = 6  # goal xyz, goal - tcp xyz


class StatePolicy(torch.nn.Module):
    """Moves read from the six numbers alone: the CNN's localisation output (`bottleneck`), or the simulator's true
    values (`oracle`, encoder None: the frame is not seen). Outputs (moves' logits, the six numbers) as the others."""

    def __init__(self, encoder: torch.nn.Module | None) -> None:
        super().__init__()
        self.encoder = encoder
        self.head = torch.nn.Sequential(torch.nn.Linear(TARGETS, 64), torch.nn.ReLU(), torch.nn.Linear(64, 64),
                                        torch.nn.ReLU(), torch.nn.Linear(64, NUM_ACTIONS))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        state = x if self.encoder is None else self.encoder(x)
        return torch.cat([self.head(state), state], 1)


def goal_targets(task: str, t: Trajectories, seeds: np.ndarray) -> np.ndarray:
    """(N, 6) float32 per frame: the goal and the goal minus the gripper, in decimetres, replayed from the seeds."""
    env = DiscreteEnv(task, render=False)
    out = []
    for e, seed in enumerate(seeds):
        start, end = t.episode_starts[e], t.episode_ends[e]
        env.reset(int(seed))
        goal = np.asarray(env.unwrapped._target_pos, np.float64)
        for a in t.actions[start:end]:
            out.append(np.concatenate([goal, goal - env.tcp]) * 10.0)
            env.step(int(a))
    env.close()
    return np.asarray(out, np.float32)


def main() -> None:
    task, weight = sys.argv[1], float(sys.argv[2])
    seed = int(sys.argv[3]) if len(sys.argv) > 3 else 0
    epochs = float(sys.argv[4]) if len(sys.argv) > 4 else 30.0
    variant = sys.argv[5] if len(sys.argv) > 5 else "frame"
    context = variant == "context"
    if variant not in ("frame", "context", "bottleneck", "oracle"):
        raise SystemExit(f"input {variant!r} is invalid; allowed: frame, context, bottleneck, oracle")
    torch.set_num_threads(1)
    train, held, train_seeds, held_seeds = quick_split(task)
    z_train = torch.from_numpy(goal_targets(task, train, train_seeds))
    z_held = torch.from_numpy(goal_targets(task, held, held_seeds))
    mean, std = z_train.mean(0), z_train.std(0)  # standardised so that no coordinate's offset dominates the loss
    z_train, z_held = (z_train - mean) / std, (z_held - mean) / std
    x_train, y_train = inputs(train, context), torch.from_numpy(train.actions)
    x_held, y_held = inputs(held, context), torch.from_numpy(held.actions)
    if variant == "oracle":
        x_train, x_held = z_train, z_held
    torch.manual_seed(seed)
    policy = (StatePolicy(None) if variant == "oracle" else StatePolicy(CNNPolicy(num_actions=TARGETS))
              if variant == "bottleneck" else (ContextCNN if context else CNNPolicy)(num_actions=NUM_ACTIONS + TARGETS))

    def prepare(x: torch.Tensor) -> torch.Tensor:
        return x if variant == "oracle" else augment(uint8_to_float(x), AugmentConfig(), g)

    opt = torch.optim.Adam(policy.parameters(), lr=1e-3)
    g = torch.Generator().manual_seed(seed)
    steps = int(round(epochs * len(x_train) / 32))
    averaged = [p.detach().clone() for p in policy.parameters()]
    t0 = time.time()
    policy.train()
    for _ in range(steps):
        idx = torch.randint(len(x_train), (32,), generator=g)
        out = policy(prepare(x_train[idx]))
        loss = F.cross_entropy(out[:, :NUM_ACTIONS], y_train[idx])
        if weight:
            loss = loss + weight * F.mse_loss(out[:, NUM_ACTIONS:], z_train[idx])
        opt.zero_grad(set_to_none=True)
        loss.backward()
        opt.step()
        with torch.no_grad():
            torch._foreach_lerp_(averaged, [p.detach() for p in policy.parameters()], 0.01)
    train_s = time.time() - t0
    with torch.no_grad():
        for p, a in zip(policy.parameters(), averaged):
            p.copy_(a)
    policy.eval()

    with torch.inference_mode():
        out = policy(x_held if variant == "oracle" else uint8_to_float(x_held))
        acc = float((out[:, :NUM_ACTIONS].argmax(1) == y_held).float().mean())
        err_cm = ((out[:, NUM_ACTIONS:] - z_held).abs() * std).mean(0).mul(10.0).tolist()  # decimetres -> cm

    first: list[torch.Tensor] = []
    steps_seen: list[tuple[np.ndarray, np.ndarray, int]] = []  # per closed-loop frame: predicted, true offset (cm), move
    descents: dict[str, list[np.ndarray]] = {"success": [], "miss": []}  # (pred x, pred y, true x, true y) there
    seen: list[np.ndarray] = []  # per closed-loop frame: |predicted - true| offset (goal - tcp), x and y, in cm

    @torch.inference_mode()
    def act(env, frame):
        goal = np.asarray(env.unwrapped._target_pos)
        true = (goal - env.tcp) * 10.0
        if variant == "oracle":
            x = ((torch.from_numpy(np.concatenate([goal, goal - env.tcp]) * 10.0).float() - mean) / std)[None]
        else:
            x = uint8_to_float(torch.from_numpy(np.ascontiguousarray(frame))[None])
        if not first:
            first.append(x)
        out = policy(torch.cat([x, first[0]], 1) if context else x)[0]
        pred = (out[NUM_ACTIONS:] * std + mean).numpy()[3:]
        seen.append(np.abs(pred - true)[:2] * 10.0)
        a = closed_loop_action(out[:NUM_ACTIONS], 0.9)
        steps_seen.append((pred[:2] * 10.0, true[:2] * 10.0, int(a)))
        return a

    ends, closed = [], {"success": [], "miss": []}
    for end, env in closed_loop(task, act):
        ends.append(end)
        moves = [m for _, _, m in steps_seen]
        level = [i for i, m in enumerate(moves) if m in (1, 2, 3, 4)]
        down = [i for i, m in enumerate(moves) if m == 6 and level and i > level[0]]
        if down:  # the first move down after the level legs: where the policy decided it was over the goal
            pred_o, true_o, _ = steps_seen[down[0]]
            descents["success" if ends[-1] == "success" else "miss"].append(np.concatenate([pred_o, true_o]))
        closed["success" if ends[-1] == "success" else "miss"].append(np.mean(seen, 0))
        final = (np.asarray(env.unwrapped._target_pos) - env.tcp)[:2] * 100.0
        if ends[-1] != "success":
            closed.setdefault("miss_final_offset_cm", []).append(np.abs(final))
        seen.clear()
        first.clear()
        steps_seen.clear()
    print(json.dumps({"task": task, "weight": weight, "input": variant, "epochs": epochs, "seed": seed, "steps": steps,
                      "train_s": round(train_s, 1), "accuracy": round(acc, 3),
                      "heldout_error_cm": {k: round(v, 2) for k, v in zip(
                          ("goal_x", "goal_y", "goal_z", "off_x", "off_y", "off_z"), err_cm)},
                      "closed_loop_offset_error_cm": {k: np.round(np.mean(v, 0), 2).tolist() for k, v in closed.items()
                                                      if v},
                      "offset_at_descent_cm_pred_xy_true_xy": {
                          k: {"mean_abs": np.round(np.abs(v).mean(0), 2).tolist(),
                              "mean_abs_pred_minus_true": np.round(np.abs(np.asarray(v)[:, :2] - np.asarray(v)[:, 2:])
                                                                   .mean(0), 2).tolist(), "n": len(v)}
                          for k, v in descents.items() if v},
                      "success": round(ends.count("success") / len(ends), 3),
                      "ends": {e: ends.count(e) for e in ("success", "stop", "cap")}}))


if __name__ == "__main__":
    main()
