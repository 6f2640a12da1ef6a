"""A reach policy's legs against the expert's on the same resets: where the failures part from the plan.

usage: python reach_legs.py RUN_DIR [RUN_DIR ...]   (each with checkpoints/<last stage>.pt and results.json)

Each run's own evaluation resets and frame settings (its results.json); the policy under the run's stop rule. For
every failed reach episode it prints the policy's moves and the expert's as runs (`+y24`: 24 moves of +y in a
row), the goal against the start and where the gripper ended; then, over all runs, how many failures overshot the
expert's level leg (its first y run longer by more than 3 moves) and how many turned the other way in x after it.
"""

from __future__ import annotations

import json
import sys
from itertools import groupby
from pathlib import Path

import numpy as np
import torch
from omegaconf import OmegaConf

from crilx.eval.success import eval_seeds, policy_actor
from crilx.experts import make_expert, step_cap
from crilx.models.policy import POLICIES
from crilx.run import policy_spec
from crilx.sim.actions import NAMES
from crilx.sim.env import DiscreteEnv, EnvSettings
from crilx.sim.rollout import rollout

TASK = "reach-v3"


def runs(actions) -> list[tuple[str, int]]:
    return [(NAMES[int(a)], len(list(group))) for a, group in groupby(actions)]


def first(legs: list[tuple[str, int]], axis: str, start: int = 0) -> int | None:
    """Index of the first leg along `axis` at or after `start`."""
    return next((i for i in range(start, len(legs)) if legs[i][0][1] == axis), None)


def x_after_y(legs: list[tuple[str, int]]) -> str | None:
    y = first(legs, "y")
    x = first(legs, "x", y + 1) if y is not None else None
    return legs[x][0] if x is not None else None


def main(dirs: list[str]) -> None:
    torch.set_num_threads(1)
    overshoot = wrong_x = failed = episodes = 0
    for d in map(Path, dirs):
        cfg = json.loads((d / "results.json").read_text())["config"]
        ckpt = sorted((d / "checkpoints").glob("stage*.pt"))[-1]
        name, kwargs, _ = policy_spec(OmegaConf.create(cfg))
        policy = POLICIES.build(name, **kwargs)
        policy.load_state_dict(torch.load(ckpt, weights_only=False)["parts"]["trainer"]["policy"])
        act = policy_actor(policy, torch.device("cpu"), cfg["eval"]["stop_threshold"])
        env = DiscreteEnv(TASK, EnvSettings(**cfg["data"]["env"]))
        expert = make_expert(TASK)
        print(f"== {d}")
        for i, seed in enumerate(eval_seeds(int(cfg["eval"]["seed"]), TASK, int(cfg["eval"]["final_episodes"]))):
            episodes += 1
            ep = rollout(env, act, seed, step_cap(TASK))
            if ep.end == "success":
                continue
            failed += 1
            goal, end = np.asarray(env.unwrapped._target_pos), env.tcp.copy()
            ex = rollout(env, expert.act, seed, 200, on_reset=expert.reset)
            pl, el = runs(ep.actions), runs(ex.actions)
            py, ey = first(pl, "y"), first(el, "y")
            over = py is not None and ey is not None and pl[py][0] == el[ey][0] and pl[py][1] > el[ey][1] + 3
            overshoot += over
            after_p, after_e = x_after_y(pl), x_after_y(el)
            turned = after_p is not None and after_e is not None and after_p != after_e
            wrong_x += turned
            print(f"reset {i}: {ep.end} at {ep.length}; goal {np.round(goal, 3)}; end - goal {np.round(end - goal, 3)}"
                  f"{'; y leg overshot' if over else ''}{'; x the other way' if turned else ''}")
            print("   policy:", " ".join(f"{n}{k}" for n, k in pl))
            print("   expert:", " ".join(f"{n}{k}" for n, k in el))
        env.close()
    print(f"failures {failed} of {episodes}; the level y leg overshot in {overshoot}; x the other way after it in "
          f"{wrong_x}")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        raise SystemExit(__doc__.strip().splitlines()[2])
    main(sys.argv[1:])
