#!/bin/bash
# reach alone, quick preset (goal marker, version 5, averaged weights), 60 epochs instead of 30, seeds 0-5
cd "$(git rev-parse --show-toplevel)"
export CRILX_DATA=/work/data OMP_NUM_THREADS=1 WANDB_SILENT=true
arm() {
  for s in "$@"; do
    python -m crilx.cli.ceiling preset=quick "task_sequence.tasks=[reach-v3]" train.epochs=60 \
      threads=1 data.workers=1 eval.workers=1 progress=false logger=none seed=$s out_root=/work/runs/marker_ab/v5_marker_60ep
  done
}
arm 0 2 4 > /work/runs/marker_ab/ep60_a.log 2>&1 &
arm 1 3 5 > /work/runs/marker_ab/ep60_b.log 2>&1 &
wait
