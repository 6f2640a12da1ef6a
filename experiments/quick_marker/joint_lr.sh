#!/bin/bash
# the offline model at the quick preset (its budget rule: as many updates as a sequential method), the policy's
# learning rate 2e-3 beside the preset's 1e-3, seeds 0-4; two runs at a time, one thread each.
# usage: joint_lr.sh OUT   (then: python -m crilx.report.record OUT/lrX/quick experiments/quick_marker/joint_lr/lrX)
out=${1:?usage: joint_lr.sh OUT}
cd "$(git rev-parse --show-toplevel)"
export CRILX_DATA=${CRILX_DATA:-/work/data} WANDB_SILENT=true
run() {  # lr seeds
  .venv/bin/crilx seed=$2 +method=joint train.lr=$1 threads=1 eval.workers=1 data.workers=1 progress=false \
    logger=none out_root=$out/lr$1 -m
}
(run 2.0e-3 0,1,2,3,4) > $out/a.log 2>&1 &
(run 1.0e-3 0,1,2,3,4) > $out/b.log 2>&1 &
wait
