#!/bin/bash
# coffee-button (seeds 0-2) and door-open (seeds 0-1) alone at the quick preset with raw weights
# (train.weight_average=0), beside the same runs at the preset's averaged weights in ../../marker/runs/.
export CRILX_DATA=${CRILX_DATA:-/work/data} WANDB_SILENT=true
ce() { crilx-ceiling --demos 20 task_sequence.limit=null progress=false threads=1 eval.workers=1 data.workers=1 \
  logger=none train.weight_average=0.0 out_root=/work/runs/ceiling_wa0 "$@"; }
for s in 0 1 2; do ce "task_sequence.tasks=[coffee-button-v3]" seed=$s; done
for s in 0 1; do ce "task_sequence.tasks=[door-open-v3]" seed=$s; done
