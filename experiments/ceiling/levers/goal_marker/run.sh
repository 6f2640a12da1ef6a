#!/bin/bash
# reach alone, the quick preset's data and budgets, averaged weights (0.99), seeds 0-5: the reach expert's two plans
# (x then y: version 3; y then x: version 5 with the marker) on plain frames and with data.env.goal_marker=true.
# As run: x then y from a worktree at 8e5f117 (version 3 registered), y then x through reach_plans.py there; with
# the current code the same arms are the plans of reach_plans.py, below. Two runs at a time, one thread each.
# usage: run.sh OUT   (then: python ../../probes/arms.py reach-v3 LABEL=OUT/ARM ...)
out=${1:?usage: run.sh OUT}
cd "$(git rev-parse --show-toplevel)"/experiments/ceiling/probes
export CRILX_DATA=${CRILX_DATA:-/work/data} WANDB_SILENT=true OMP_NUM_THREADS=1
arm() {  # plan marker
  for s in 0 1 2 3 4 5; do
    python reach_plans.py $1 --demos 20 preset=quick "task_sequence.tasks=[reach-v3]" train.weight_average=0.99 \
      data.workers=1 threads=1 eval.workers=1 progress=false logger=none data.env.goal_marker=$2 seed=$s \
      out_root=$out/${1}_marker=$2
  done
}
arm x-then-y false & arm x-then-y true; wait
arm y-then-x false & arm y-then-x true; wait
