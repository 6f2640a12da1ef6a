#!/bin/bash
# rehearsal at the quick preset with the policy's learning rate 2e-3 (the preset's: 1e-3), seeds 0-1; two runs at a
# time, one thread each.   usage: rehearsal_lr.sh OUT
out=${1:?usage: rehearsal_lr.sh OUT}
cd "$(git rev-parse --show-toplevel)"
export CRILX_DATA=${CRILX_DATA:-/work/data} WANDB_SILENT=true
for s in 0 1; do
  .venv/bin/crilx seed=$s +method=rehearsal train.lr=2.0e-3 threads=1 eval.workers=1 data.workers=1 progress=false \
    logger=none out_root=$out/lr2.0e-3 > $out/seed$s.log 2>&1 &
done
wait
