#!/bin/bash
# the quick preset with the policy trained on batches of 16 (train.batch_size; the preset's is 32) at the same 30
# epochs: the offline model and rehearsal, seeds 0-4, two runs at a time; rerun to resume
cd "$(git rev-parse --show-toplevel)"
export CRILX_DATA=${CRILX_DATA:-/work/data} OMP_NUM_THREADS=1 WANDB_SILENT=true
.venv/bin/crilx seed=0,1,2,3,4 +method=joint,rehearsal train.batch_size=16 \
  preset=quick threads=1 eval.workers=1 data.workers=1 progress=false logger=none out_root=${1:?usage: run.sh OUT} \
  hydra/launcher=joblib hydra.launcher.n_jobs=2 -m
