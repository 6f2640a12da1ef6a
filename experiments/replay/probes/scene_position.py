"""Does a replayed task fail where its scene is unlike the mean scene? Final success split by where the task's
variable object lies on each evaluation reset.

A first-frame generator that has collapsed draws every episode's average scene (section 5: the button's box or
the drawer at their mean place). A policy that learns the task again from that replay can only learn the mean
scene's path, so its successes would gather on the resets whose object lies near the mean of the training
resets. This probe reads, for each of the 30 final evaluation resets, the task's target position from the
simulator (reach: the goal; button-press: the pressed button; drawer-open: the open handle; no rendering), its
distance in the table's plane from the mean over the run's training demonstrations (the run's own split of the
store), and each run's final episode ends from results.json; then success on the nearer and the farther half.

    python experiments/replay/probes/scene_position.py TASK LABEL=DIR [LABEL=DIR ...]

Each DIR holds quick-preset runs (found and loaded by the report's own reader; runs not yet complete are left
out); episodes are pooled over their seeds.
"""
import sys
from pathlib import Path

import numpy as np

from crilx.config import compose_config
from crilx.data.split import split_episodes
from crilx.data.store import DemoStore
from crilx.eval.success import eval_seeds
from crilx.report.collect import collect
from crilx.report.intervals import wilson
from crilx.sim.env import DiscreteEnv
from crilx.sources import spec_for_task


def target_xy(env: DiscreteEnv, seed: int) -> np.ndarray:
    env.reset(int(seed))
    return np.asarray(env.unwrapped._target_pos, np.float64)[:2].copy()


def main(task: str, arms: list[tuple[str, Path]]) -> None:
    cfg = compose_config(["preset=quick"])
    seeds = DemoStore(cfg.data.root).seeds(spec_for_task(task, cfg))
    train, _ = split_episodes(len(seeds), cfg.data.heldout_episodes, cfg.data.split_seed)
    env = DiscreteEnv(task, render=False)
    mean = np.mean([target_xy(env, seeds[i]) for i in train], axis=0)
    resets = eval_seeds(cfg.eval.seed, task, cfg.eval.final_episodes)
    dist = np.array([np.linalg.norm(target_xy(env, s) - mean) for s in resets])
    near = dist <= np.median(dist)
    print(f"{task}: {len(resets)} evaluation resets, distance from the training mean {100 * dist.min():.1f} to "
          f"{100 * dist.max():.1f} cm (median {100 * np.median(dist):.1f})\n")
    print("| runs | seeds | success, nearer half [95%] | success, farther half [95%] |")
    print("| --- | ---: | ---: | ---: |")
    for label, root in arms:
        hits = {True: [], False: []}
        runs = [r for r in collect(root).runs if r.complete and r.final_episodes]
        for run in runs:
            ends = np.asarray(run.final_episodes[run.tasks.index(task)][0]) == "success"
            for half in (True, False):
                hits[half] += list(ends[near == half])
        cells = []
        for half in (True, False):
            k, n = int(np.sum(hits[half])), len(hits[half])
            lo, hi = wilson(k, n)
            cells.append(f"{k}/{n} = {k / n:.2f} [{lo:.2f}, {hi:.2f}]")
        print(f"| {label} | {len(runs)} | {cells[0]} | {cells[1]} |")


if __name__ == "__main__":
    arms = [(a.rpartition("=")[0], Path(a.rpartition("=")[2])) for a in sys.argv[2:]]
    main(sys.argv[1], arms)
