#!/bin/bash
# reach alone, quick preset (goal marker, version 5, averaged weights, 30 epochs), seeds 0-5: the policy's learning
# rate and batch at the same epochs, beside the preset's (lr 1e-3, batch 32). Two runs at a time, one thread each.
# usage: lr.sh OUT   (then: python ../../probes/arms.py reach-v3 LABEL=OUT/ARM ...)
out=${1:?usage: lr.sh OUT}
cd "$(git rev-parse --show-toplevel)"
export CRILX_DATA=${CRILX_DATA:-/work/data} OMP_NUM_THREADS=1 WANDB_SILENT=true
run() {  # seed lr batch
  .venv/bin/python -m crilx.cli.ceiling preset=quick "task_sequence.tasks=[reach-v3]" train.lr=$2 train.batch_size=$3 \
    threads=1 data.workers=1 eval.workers=1 progress=false logger=none seed=$1 out_root=$out/lr$2_b$3
}
queue() { for s in "$@"; do run $s 1.0e-3 32; run $s 2.0e-3 32; run $s 2.0e-3 64; done; }
queue 0 2 4 > $out/a.log 2>&1 &
queue 1 3 5 > $out/b.log 2>&1 &
wait
