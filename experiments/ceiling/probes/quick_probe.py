"""What the single-task policy probes share: the quick preset's split of one task's demonstrations, and the
closed-loop evaluation on the run's 30 resets, so every probe trains and scores on the same data and resets."""

from __future__ import annotations

from collections.abc import Callable, Iterator

import numpy as np

from crilx.config import compose_config
from crilx.data.split import split_episodes
from crilx.data.store import DemoStore
from crilx.eval.success import eval_seeds
from crilx.sim.env import DiscreteEnv
from crilx.sim.rollout import rollout
from crilx.sources import spec_for_task
from crilx.trajectories import Trajectories

CAPS = {"reach-v3": 80}


def quick_split(task: str) -> tuple[Trajectories, Trajectories, np.ndarray, np.ndarray]:
    """(train, held-out, their reset seeds) of `task` as the quick preset splits them; reads $CRILX_DATA."""
    cfg = compose_config(["preset=quick"])
    spec = spec_for_task(task, cfg)
    store = DemoStore(cfg.data.root)
    demos, seeds = store.load(spec), store.seeds(spec)
    train_ids, held_ids = split_episodes(demos.num_episodes, int(cfg.data.heldout_episodes), int(cfg.data.split_seed))
    return demos.select(train_ids), demos.select(held_ids), seeds[train_ids], seeds[held_ids]


def closed_loop(task: str, act: Callable) -> Iterator[tuple[str, DiscreteEnv]]:
    """Each evaluation episode's end reason, with the env left where the episode ended."""
    env = DiscreteEnv(task)
    try:
        for s in eval_seeds(1000, task, 30):
            yield rollout(env, act, s, CAPS.get(task, 100)).end, env
    finally:
        env.close()


def ends_summary(ends: list[str]) -> dict:
    return {"success": round(ends.count("success") / len(ends), 3),
            "ends": {e: ends.count(e) for e in ("success", "stop", "cap")}}
