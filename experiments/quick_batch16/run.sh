#!/bin/bash
# The quick sweep (seven methods x five seeds, two runs at a time, one torch thread each, as `make sweep` runs it)
# with the policy trained on batches of 16 (train.batch_size; the preset's is 32) at the same 30 epochs.
# usage: run.sh OUT   (rerun to resume: finished runs are skipped), then
#   python -m crilx.report.record OUT/quick experiments/quick_batch16/runs
#   crilx-report experiments/quick_batch16/runs --out experiments/quick_batch16
cd "$(git rev-parse --show-toplevel)"
export CRILX_DATA=${CRILX_DATA:-/work/data} WANDB_SILENT=true
.venv/bin/crilx +method=cril,joint,rehearsal,dgr,finetune,tdgr,cril_vae seed=0,1,2,3,4 preset=quick \
  train.batch_size=16 threads=1 eval.workers=1 progress=false logger=none out_root=${1:?usage: run.sh OUT} \
  hydra/launcher=joblib hydra.launcher.n_jobs=2 -m
