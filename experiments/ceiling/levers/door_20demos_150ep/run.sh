#!/usr/bin/env bash
# door-open, 20 demonstrations, 150 epochs: as many policy updates as 100 demonstrations x 30 epochs
crilx-ceiling --demos 20 \
  'task_sequence.tasks=[door-open-v3]' task_sequence.limit=null train.epochs=150 train.bf16=true \
  train.channels_last=true train.curve_every=250 eval.stop_threshold=0.9 progress=false logger=none threads=1 \
  out_root=${OUT:-/tmp/ceiling_e150}
