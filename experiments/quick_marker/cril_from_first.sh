#!/bin/bash
# cril, the U-Net predictor drawing every frame from the episode's first frame and the net move since it
# (predictor.from_first), four bias images a task; the quick preset with the goal marker, seeds 0-4, two runs at a
# time, one thread each: the arm beside cril_unet_modes4/ (the same without from_first).
# usage: cril_from_first.sh OUT   (then: python -m crilx.report.record OUT/quick experiments/quick_marker/cril_unet_modes4_from_first)
out=${1:?usage: cril_from_first.sh OUT}
cd "$(git rev-parse --show-toplevel)"
mkdir -p "$out"
export CRILX_DATA=${CRILX_DATA:-/work/data} WANDB_SILENT=true
run() {
  .venv/bin/crilx seed=$1 +method=cril predictor=unet budget.gan_task_bias_modes=4 predictor.from_first=true \
    threads=1 eval.workers=1 data.workers=1 progress=false logger=none out_root="$out" -m
}
run 0,2,4 > "$out/a.log" 2>&1 &
run 1,3 > "$out/b.log" 2>&1 &
wait
