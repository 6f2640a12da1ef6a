"""Where a reach policy ends, against the goal: the probe behind "what still limits reach" in the README.

usage: python reach_failures.py RUN_DIR/checkpoints/stage1.pt   (12 of the run's evaluation resets, stop rule 0.9)
"""

import sys
from collections import Counter

import numpy as np
import torch

from crilx.eval.success import eval_seeds, policy_actor
from crilx.models.policy import POLICIES
from crilx.sim.actions import NAMES
from crilx.sim.env import DiscreteEnv
from crilx.sim.rollout import rollout

policy = POLICIES.build("cnn")
policy.load_state_dict(torch.load(sys.argv[1], weights_only=False)["parts"]["trainer"]["policy"])
act = policy_actor(policy, torch.device("cpu"), stop_threshold=0.9)
env = DiscreteEnv("reach-v3")
for seed in eval_seeds(1000, "reach-v3", 30)[:12]:
    episode = rollout(env, act, seed, 80)
    goal = np.asarray(env.unwrapped._target_pos)
    print(episode.end, episode.length, "goal", np.round(goal, 3), "tcp - goal", np.round(env.tcp - goal, 3),
          dict(Counter(NAMES[a] for a in episode.actions)))
