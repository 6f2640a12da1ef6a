#!/bin/bash
# cril, the U-Net predictor and four bias images a task, every imagined frame labelled with the previous policy's
# distribution over the moves (replay.soft_labels=true), not only its likeliest move; the quick preset with the goal
# marker, seeds 0-4, two runs at a time, one thread each: the arm beside cril_unet_modes4/ (the same, hard labels).
# usage: cril_soft.sh OUT   (then: python -m crilx.report.record OUT/quick experiments/quick_marker/cril_unet_modes4_soft)
out=${1:?usage: cril_soft.sh OUT}
cd "$(git rev-parse --show-toplevel)"
mkdir -p "$out"
export CRILX_DATA=${CRILX_DATA:-/work/data} WANDB_SILENT=true
run() {
  .venv/bin/crilx seed=$1 +method=cril predictor=unet budget.gan_task_bias_modes=4 replay.soft_labels=true \
    threads=1 eval.workers=1 data.workers=1 progress=false logger=none out_root="$out" -m
}
run 0,2,4 > "$out/a.log" 2>&1 &
run 1,3 > "$out/b.log" 2>&1 &
wait
