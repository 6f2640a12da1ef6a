#!/bin/bash
# cril, the U-Net predictor, four bias images a task and soft labels (cril_unet_modes4_soft/), with the next-frame
# predictor trained for STEPS updates a stage instead of the preset's 200; the quick preset with the goal marker,
# the seeds given (default 0-4), two runs at a time, one thread each.
# usage: cril_pred_steps.sh OUT STEPS [SEEDS_A SEEDS_B]
#   (then: python -m crilx.report.record OUT/quick experiments/quick_marker/cril_unet_modes4_soft_pred$STEPS)
out=${1:?usage: cril_pred_steps.sh OUT STEPS [SEEDS_A SEEDS_B]}
steps=${2:?usage: cril_pred_steps.sh OUT STEPS [SEEDS_A SEEDS_B]}
cd "$(git rev-parse --show-toplevel)"
mkdir -p "$out"
export CRILX_DATA=${CRILX_DATA:-/work/data} WANDB_SILENT=true
run() {
  .venv/bin/crilx seed=$1 +method=cril predictor=unet budget.gan_task_bias_modes=4 replay.soft_labels=true \
    budget.predictor_steps="$steps" threads=1 eval.workers=1 data.workers=1 progress=false logger=none \
    out_root="$out" -m
}
run "${3:-0,2,4}" > "$out/a.log" 2>&1 &
run "${4:-1,3}" > "$out/b.log" 2>&1 &
wait
