#!/bin/bash
# the offline model at the quick preset with train.offline_mix=sequential (each task drawn as often as over a
# sequential run with balanced replay), one thread a run: the runs of sweep/runs/joint (the preset's mix since then,
# so at main `make sweep METHODS=joint` makes the same runs), beside joint_balanced/ (the paper's equal shares).
# usage: joint_mix.sh OUT SEEDS   (then: python -m crilx.report.record OUT/quick experiments/quick_marker/sweep/runs)
out=${1:?usage: joint_mix.sh OUT SEEDS}
seeds=${2:-0,1,2,3,4}
cd "$(git rev-parse --show-toplevel)"
export CRILX_DATA=${CRILX_DATA:-/work/data} WANDB_SILENT=true
.venv/bin/crilx seed=$seeds +method=joint train.offline_mix=sequential threads=1 eval.workers=1 data.workers=1 \
  progress=false logger=none out_root="$out" -m
