#!/bin/bash
# Reach alone, 20 demonstrations, the quick preset's budgets (30 epochs fp32, stop rule 0.9, 30 episodes),
# seeds 0-2: frames rendered without anti-aliasing (the default) against 4x multisampling. Two runs at a time.
cd "$(git rev-parse --show-toplevel)"
for seed in 0 1 2; do
  for m in 0 4; do
    crilx-ceiling --demos 20 preset=quick task_sequence.limit=1 seed=$seed data.env.msaa_samples=$m \
      threads=1 eval.workers=1 progress=false out_root=/work/msaa/m$m &
  done
  wait
done
