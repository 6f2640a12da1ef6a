#!/bin/bash
# cril, the U-Net predictor anchored to each episode's first frame and trained on noisy inputs (0.1), four bias
# images a task; the quick preset with the goal marker, seeds 0-4, two runs at a time, one thread each.
# usage: cril_anchor.sh OUT   (then: python -m crilx.report.record OUT/quick experiments/quick_marker/cril_unet_modes4_anchor)
out=${1:?usage: cril_anchor.sh OUT}
cd "$(git rev-parse --show-toplevel)"
export CRILX_DATA=${CRILX_DATA:-/work/data} WANDB_SILENT=true
run() {
  .venv/bin/crilx seed=$1 +method=cril predictor=unet budget.gan_task_bias_modes=4 budget.predictor_anchor=true \
    predictor.input_noise=0.1 threads=1 eval.workers=1 data.workers=1 progress=false logger=none out_root=$out -m
}
run 0,2,4 > $out/a.log 2>&1 &
run 1,3 > $out/b.log 2>&1 &
wait
