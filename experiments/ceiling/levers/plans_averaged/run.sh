#!/bin/bash
# reach alone, 20 demos, quick budgets, weights averaged (0.99): three expert plans, seeds 0-2, one run at a time
cd "$(git rev-parse --show-toplevel)"/experiments/ceiling/probes
export CRILX_DATA=/work/data WANDB_SILENT=true
for seed in 0 1 2; do
  for plan in registered beside y-then-x; do
    python reach_plans.py $plan --demos 20 preset=quick task_sequence.limit=1 seed=$seed \
      train.weight_average=0.99 data.workers=1 threads=1 eval.workers=1 progress=false \
      out_root=/work/reach_plans/$plan > /work/reach_plans_${plan}_s$seed.log 2>&1
  done
done
