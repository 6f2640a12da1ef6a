"""Does a reach policy read where the dot is, or replay a few memorised paths? Its level moves against the
expert's on the same resets.

For each evaluation reset the expert and the policy (stop rule 0.9) are rolled out; the probe counts each one's
signed level moves (+x minus -x, +y minus -y). A policy that reads the dot's position follows the expert's
counts reset by reset; one that replays templates gives a few values whatever the goal.

usage: python reach_templates.py CHECKPOINT [RESETS]   (default 30, the run's evaluation resets)
"""

from __future__ import annotations

import sys

import numpy as np
import torch

from crilx.eval.success import eval_seeds, policy_actor
from crilx.experts import make_expert
from crilx.models.policy import POLICIES
from crilx.sim.env import DiscreteEnv
from crilx.sim.rollout import rollout


def signed_moves(actions: np.ndarray) -> tuple[int, int]:
    a = np.asarray(actions)
    return int((a == 1).sum() - (a == 2).sum()), int((a == 3).sum() - (a == 4).sum())


if __name__ == "__main__":
    resets = int(sys.argv[2]) if len(sys.argv) > 2 else 30
    policy = POLICIES.build("cnn")
    policy.load_state_dict(torch.load(sys.argv[1], weights_only=False)["parts"]["trainer"]["policy"])
    act = policy_actor(policy, torch.device("cpu"), stop_threshold=0.9)
    env, expert = DiscreteEnv("reach-v3"), make_expert("reach-v3")
    rows = []
    for seed in eval_seeds(1000, "reach-v3", resets):
        ex = rollout(env, expert.act, seed, 80, on_reset=expert.reset)
        po = rollout(env, act, seed, 80)
        rows.append((*signed_moves(ex.actions), *signed_moves(po.actions), po.end == "success"))
    r = np.array(rows, float)
    for axis, (e, p) in (("x", (0, 2)), ("y", (1, 3))):
        print(f"{axis}: expert moves {sorted(set(r[:, e].astype(int)))}; policy moves {sorted(set(r[:, p].astype(int)))};"
              f" correlation {np.corrcoef(r[:, e], r[:, p])[0, 1]:.2f}; mean |policy - expert| "
              f"{np.abs(r[:, p] - r[:, e]).mean():.1f} moves")
    print(f"success {r[:, 4].mean():.2f} over {len(r)} resets")
