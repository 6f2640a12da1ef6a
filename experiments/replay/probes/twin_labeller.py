"""Can the labelling policy learn to read the predictor's frames? On a saved cril run restored right after reach's own
stage, roll the predictor out along each of reach's training demonstrations under the expert's own moves (each real
frame's imagined twin, labelled with the expert's move there), and train a copy of the policy further on the real
frames and their twins; a second copy trains as long on the real frames alone (the control: the same updates). Then,
for the run's policy and the two copies: closed-loop success on the evaluation resets (real frames), the imagined
plans made from those resets' first frames executed open loop in the simulator (as `plan_success.py`), and on the
held-out demonstrations' twins how often the policy names the expert's move, by move.

Why: on imagined twins the stage-1 policy names the expert's x move onto the goal on 0.00-0.29 of frames against
about 0.7 on the real ones (section 12), and reach's imagined plans succeed 8 of 30 times where the same policy
succeeds 25 of 30 in closed loop (section 17): the replay's labeller misreads the frames it labels.

    python experiments/replay/probes/twin_labeller.py RUN_DIR [--steps N]
"""
import argparse
import copy
from pathlib import Path

import numpy as np
import torch
from rollout import open_loop, plan_succeeds, restore

from crilx.eval.success import eval_seeds, policy_actor
from crilx.frames import to_tensor
from crilx.machine import describe
from crilx.replay.cril import imagine
from crilx.sim.actions import NAMES
from crilx.sim.env import DiscreteEnv, EnvSettings
from crilx.sim.rollout import rollout
from crilx.train.policy_trainer import PolicyTrainer
from crilx.trajectories import Trajectories

TASK, N = "reach-v3", 30

ap = argparse.ArgumentParser()
ap.add_argument("run", type=Path)
ap.add_argument("--steps", type=int, default=1000, help="updates of each copy (default 1000)")
args = ap.parse_args()
torch.set_num_threads(1)
cfg, parts = restore(args.run, 1)
policy, strategy = parts.trainer.policy, parts.strategy
predictor = strategy.predictor
parts.stream.begin_stage(0, [0])
train, held_t = parts.stream.training(0), parts.stream.heldout(0, "diagnostics")


def twins(data: Trajectories) -> Trajectories:
    eps = []
    for i in range(data.num_episodes):
        f, a = data.episode(i)
        eps.append((open_loop(predictor, f, a, len(f)), a))
    return Trajectories.from_episodes(eps, 0, replayed=True)


def further(data: Trajectories) -> torch.nn.Module:
    copy_ = copy.deepcopy(policy)
    trainer = PolicyTrainer(copy_, cfg.train.lr, parts.trainer.augment_cfg, torch.device("cpu"), seed=cfg.seed + 99,
                            weight_average=cfg.train.weight_average)
    trainer.fit(data, args.steps, cfg.train.batch_size)
    return trainer.policy.eval()


train_twins, held_twins = twins(train), twins(held_t)
arms = {"the run's policy": policy.eval(), f"+{args.steps} updates, real frames": further(train),
        f"+{args.steps} updates, real frames and twins": further(Trajectories.concat([train, train_twins]))}

cap = max(2, int(round(strategy.caps[0] * strategy.length_margin)))
seeds = eval_seeds(parts.evaluator.eval_seed, TASK, N)
env = DiscreteEnv(TASK, EnvSettings(**cfg.data.env))
first = np.stack([env.reset(s) for s in seeds])



def names_expert(p: torch.nn.Module, data: Trajectories) -> dict[int, float]:
    with torch.inference_mode():
        said = p(to_tensor(data.frames, "cpu")).argmax(1).numpy()
    return {int(m): float((said[data.actions == m] == m).mean()) for m in np.unique(data.actions)}


print(f"{args.run} after stage 0, {TASK}; {train.num_episodes} training demonstrations, {train_twins.num_frames} twin "
      f"frames; CPU: {describe()['cpu']}\n")
moves = sorted(int(m) for m in np.unique(held_t.actions))
print("| policy | closed loop, real frames | imagined plans in the simulator | imagined length | held-out: names the "
      "expert's move, real / twin: " + ", ".join(NAMES[m] for m in moves) + " |")
print("| --- | ---: | ---: | ---: | --- |")
for name, p in arms.items():
    eps = imagine(first, 0, p, predictor, cap, torch.device("cpu"), strategy.imagine_end,
                  min(strategy.shortest[0], cap), soft=strategy.soft_labels)
    ok = sum(plan_succeeds(env, s, e[1]) for s, e in zip(seeds, eps, strict=True))
    act = policy_actor(p, torch.device("cpu"), cfg.eval.get("stop_threshold"))
    closed = sum(rollout(env, act, s, cap).success for s in seeds)
    real, twin = names_expert(p, held_t), names_expert(p, held_twins)
    cells = ", ".join(f"{real[m]:.2f} / {twin[m]:.2f}" for m in moves)
    print(f"| {name} | {closed}/{N} | {ok}/{N} | {np.mean([len(e[1]) for e in eps]):.1f} | {cells} |", flush=True)
