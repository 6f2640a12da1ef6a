#!/bin/bash
# cril at the quick preset with the policy's learning rate LR instead of the preset's 1e-3 (every stage, replay
# labelling policy included); the seeds given (default 0,2 and 1,3), two runs at a time, one thread each.
# usage: cril_lr.sh OUT LR [SEEDS_A SEEDS_B]
#   (then: python -m crilx.report.record OUT/quick experiments/quick_replay/cril_lr$LR)
out=${1:?usage: cril_lr.sh OUT LR [SEEDS_A SEEDS_B]}
lr=${2:?usage: cril_lr.sh OUT LR [SEEDS_A SEEDS_B]}
cd "$(git rev-parse --show-toplevel)"
mkdir -p "$out"
export CRILX_DATA=${CRILX_DATA:-/work/data} WANDB_SILENT=true
run() {
  .venv/bin/crilx seed=$1 +method=cril train.lr="$lr" threads=1 eval.workers=1 data.workers=1 progress=false \
    logger=none out_root="$out" -m
}
run "${3:-0,2}" > "$out/a.log" 2>&1 &
run "${4:-1,3}" > "$out/b.log" 2>&1 &
wait
