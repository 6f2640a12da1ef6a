"""Would an imagined trajectory's moves finish the task in the simulator? On a saved cril run restored right after
reach's own stage, imagine reach from the real first frames of the evaluation resets, as cril imagines it from
generated ones (the same policy, predictor, cap and end rule), then execute each imagined move sequence open loop
in the simulator from the same reset: Meta-World says whether the imagined plan succeeds. Beside it, the same
policy in closed loop on those resets (real frames), and where the imagined moves first part from the closed-loop
ones. A predictor whose frames answer the moves as the simulator does gives plans that succeed as often as the
policy does in closed loop.

Also printed: whether the policy's p(stop) on a trajectory's last imagined frame tells the plans that succeed from
the others (a way to pick the imagined trajectories worth replaying, if it did).

    python experiments/replay/probes/plan_success.py RUN_DIR [--stage N] [--refit KEY=VALUE ...]

--stage: restore the run right after its N-th stage (1, the default: reach's own; 2: after button-press, the models
that imagine the reach replay the third stage learns from).

--refit: instead of the run's own predictor, one built from the run's predictor config with these settings changed
(none: the same config), trained as stage 0 trains it (reach's training split, the run's predictor steps, batch
and seed), so that predictor settings compare under the same labelling policy.
"""
import argparse
from pathlib import Path

import numpy as np
import torch
from rollout import plan_succeeds, refit, restore

from crilx.eval.success import eval_seeds, policy_actor
from crilx.frames import to_tensor
from crilx.machine import describe
from crilx.replay.cril import imagine
from crilx.sim.actions import NAMES, STOP
from crilx.sim.env import DiscreteEnv, EnvSettings
from crilx.sim.rollout import rollout

TASK = "reach-v3"
N = 30

ap = argparse.ArgumentParser()
ap.add_argument("run", type=Path)
ap.add_argument("--stage", type=int, default=1)
ap.add_argument("--refit", nargs="*", default=None, metavar="KEY=VALUE")
args = ap.parse_args()
torch.set_num_threads(1)
cfg, parts = restore(args.run, args.stage)
policy, strategy = parts.trainer.policy, parts.strategy
predictor, label = strategy.predictor, "the run's predictor"
if args.refit is not None:
    predictor, label = refit(cfg, parts, args.refit)
cap = max(2, int(round(strategy.caps[0] * strategy.length_margin)))
seeds = eval_seeds(parts.evaluator.eval_seed, TASK, N)
env = DiscreteEnv(TASK, EnvSettings(**cfg.data.env))
first = np.stack([env.reset(s) for s in seeds])
eps = imagine(first, 0, policy, predictor, cap, torch.device("cpu"), strategy.imagine_end,
              min(strategy.shortest[0], cap), soft=strategy.soft_labels)

ok = np.array([plan_succeeds(env, s, e[1]) for s, e in zip(seeds, eps, strict=True)])
act = policy_actor(policy, torch.device("cpu"), cfg.eval.get("stop_threshold"))
closed = [rollout(env, act, s, cap) for s in seeds]
with torch.inference_mode():
    ps = policy(to_tensor(np.stack([f[-1] for f, *_ in eps]), "cpu")).softmax(1)[:, STOP].numpy()
ln = np.array([len(e[1]) for e in eps])
parted = []
for e, c in zip(eps, closed, strict=True):
    a, b = e[1], c.actions
    n = min(len(a), len(b))
    diff = np.flatnonzero(a[:n] != b[:n])
    parted.append((int(diff[0]), NAMES[int(b[diff[0]])], NAMES[int(a[diff[0]])]) if len(diff) else None)
hi = ps >= np.median(ps)
print(f"{args.run} after stage {args.stage - 1}, {TASK}, {label}; CPU: {describe()['cpu']}")
print(f"imagined plans executed in the simulator: {ok.sum()}/{N} succeed ({ok.mean():.2f}); the policy in closed loop "
      f"on the same resets: {sum(c.success for c in closed)}/{N}")
print(f"imagined length {ln.mean():.1f} (succeeding plans {ln[ok].mean() if ok.any() else float('nan'):.1f}); "
      f"closed-loop length {np.mean([c.length for c in closed]):.1f}")
first_parts = [p for p in parted if p is not None]
if first_parts:
    at = np.array([p[0] for p in first_parts])
    def tally(moves: list[str]) -> str:
        return ", ".join(f"{m} {c}" for m, c in zip(*np.unique(moves, return_counts=True), strict=True))

    print(f"imagined moves part from the closed-loop ones at move {np.median(at):.0f} (median; quartiles "
          f"{np.percentile(at, 25):.0f}-{np.percentile(at, 75):.0f}), where the closed loop makes "
          f"{tally([p[1] for p in first_parts])}; the imagined one {tally([p[2] for p in first_parts])}")
print(f"p(stop) on the last imagined frame: quartiles {np.percentile(ps, [25, 50, 75]).round(2).tolist()}; plans "
      f"succeeding above the median {ok[hi].mean():.2f}, below {ok[~hi].mean():.2f}")
