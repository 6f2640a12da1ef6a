"""Where should an imagined reach trajectory end? The sweep's cril after stage 0 imagines reach from the real first
frames of the 30 evaluation resets (the run's policy, predictor, cap; soft labels), every trajectory run to the cap.
Each imagined move sequence is executed in the simulator, which says at which move it would first succeed (the end a
real episode would have). Then two end rules are compared: where each ends against that move, and the moves of the
frames each keeps: the preset's `peak` and the same with the leg cap (`budget.imagine_leg_cap`, the task's longest
runs from its training demonstrations, as a run keeps them).

    python imagine_ends.py RUN_DIR
"""
import sys
from pathlib import Path

import numpy as np
import torch

from rollout import restore

from crilx.eval.success import eval_seeds
from crilx.machine import describe
from crilx.replay.cril import end_on_leg_cap, imagine, longest_runs
from crilx.sim.actions import NAMES, STOP
from crilx.sim.env import DiscreteEnv, EnvSettings

torch.set_num_threads(1)
TASK, N = "reach-v3", 30
run = Path(sys.argv[1])
cfg, parts = restore(run, 1)
policy, strategy = parts.trainer.policy, parts.strategy
cap = max(2, int(round(strategy.caps[0] * strategy.length_margin)))
shortest = min(strategy.shortest[0], cap)
seeds = eval_seeds(parts.evaluator.eval_seed, TASK, N)
env = DiscreteEnv(TASK, EnvSettings(**cfg.data.env))
first = np.stack([env.reset(s) for s in seeds])
# run every trajectory to the cap: an end rule that never ends ("argmax" with stop masked) is imitated by the cap
eps = imagine(first, 0, policy, strategy.predictor, cap, torch.device("cpu"), "peak", shortest, soft=True)
full = imagine(first, 0, policy, strategy.predictor, cap, torch.device("cpu"), "argmax", 1, soft=True)
# p(stop) along each full trajectory
with torch.inference_mode():
    from crilx.frames import to_tensor
    pst = [policy(to_tensor(f, "cpu")).softmax(1)[:, STOP].numpy() for f, *_ in full]


def success_at(seed, actions):
    env.reset(seed)
    for i, a in enumerate(actions):
        if int(a) == STOP:
            return None
        if env.step(int(a))[1]:
            return i + 1
    return None


demos = parts.stream._demos[0].select(parts.stream._splits[0][0])  # reach's training split (outside the ledger)
runs = longest_runs(demos.actions, demos.episode_ends)
moves = np.zeros((cap, N), np.int64)
for i, (_, a, *_) in enumerate(full):
    moves[: len(a), i] = a
    moves[len(a):, i] = a[-1]
leg_len, _ = end_on_leg_cap(moves, np.array([len(e[1]) for e in eps]), np.ones(N, bool), runs, shortest)
true_end = [success_at(s, e[1]) for s, e in zip(seeds, full, strict=True)]
print(f"{run}, after stage 0, {TASK}; cap {cap}, shortest {shortest}; CPU: {describe()['cpu']}")
print(f"full-length imagined plans that succeed in the simulator: {sum(t is not None for t in true_end)}/{N}; "
      f"success at move (median) {np.median([t for t in true_end if t] or [np.nan]):.0f}")
lens_peak = np.array([len(e[1]) for e in eps])
print(f"'peak' (the preset's) lengths: mean {lens_peak.mean():.1f}, quartiles {np.percentile(lens_peak, [25, 50, 75])}")
tail = [lens_peak[i] - t for i, t in enumerate(true_end) if t]
print(f"  on the succeeding plans, frames kept past the simulator's success: mean {np.mean(tail):.1f}")
acts = np.concatenate([e[1] for e in eps])
print("  moves kept: " + " ".join(f"{NAMES[k]} {int((acts == k).sum())}" for k in range(7)))
print(f"leg cap (longest real runs {dict(zip(NAMES, runs.tolist()))}): lengths mean {leg_len.mean():.1f}, "
      f"quartiles {np.percentile(leg_len, [25, 50, 75])}")
gap = [leg_len[i] - t for i, t in enumerate(true_end) if t]
print(f"  on the succeeding plans, its end minus the simulator's success: {gap} (mean {np.mean(gap):+.1f})")
kept = np.concatenate([full[i][1][: leg_len[i]] for i in range(N)])
print("  moves kept: " + " ".join(f"{NAMES[k]} {int((kept == k).sum())}" for k in range(7)))
for i, (t, p) in enumerate(zip(true_end, pst, strict=True)):
    a = full[i][1]
    s = "".join({"stop": ".", "+x": "X", "-x": "x", "+y": "Y", "-y": "y", "+z": "Z", "-z": "z"}[NAMES[k]] for k in a)
    print(f"  {i:2d} sim success at {t if t else '-':>3} peak end {lens_peak[i]:3d} leg-cap end {leg_len[i]:3d}  {s}")
    print(f"     p(stop)x100 every 4th from move {shortest}: " + " ".join(f"{int(100 * v):2d}" for v in p[shortest - 1::4]))
