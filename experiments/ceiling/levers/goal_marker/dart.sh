#!/bin/bash
# reach alone, quick preset, averaged weights, expert version 5 with the goal marker: DART 0.1, seeds 0-5
cd "$(git rev-parse --show-toplevel)"
export CRILX_DATA=/work/data OMP_NUM_THREADS=1 WANDB_SILENT=true
arm() {
  for s in "$@"; do
    python -m crilx.cli.ceiling preset=quick "task_sequence.tasks=[reach-v3]" train.weight_average=0.99 \
      threads=1 data.workers=1 eval.workers=1 progress=false logger=none data.env.goal_marker=true data.dart_noise=0.1 \
      seed=$s out_root=/work/runs/marker_ab/v5_marker_dart0.1
  done
}
arm 0 2 4 > /work/runs/marker_ab/dart_a.log 2>&1 &
sleep 60  # the first arm collects the demonstrations; the second finds them cached
arm 1 3 5 > /work/runs/marker_ab/dart_b.log 2>&1 &
wait
