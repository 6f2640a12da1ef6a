#!/bin/bash
# Reach alone, 20 demonstrations, the quick preset's budgets (30 epochs fp32, stop rule 0.9, 30 episodes), seeds 0
# and 1: the reach expert of version 3 (worktree at 41d3048) against the side-step plan tried as version 4
# (worktree at c3beed7). Both worktrees share one data root; the expert version keys the cache.
for seed in 0 1; do
  for v in v3 v4; do
    (cd /work/wt_$v && PYTHONPATH=$PWD/src CRILX_DATA=/work/data crilx-ceiling --demos 20 preset=quick \
        task_sequence.limit=1 seed=$seed threads=1 eval.workers=1 progress=false out_root=/work/reach_ab/$v) &
  done
  wait
done
