#!/usr/bin/env bash
# door-open, 20 demonstrations, 60 epochs: a point on the success-against-epochs curve
crilx-ceiling --demos 20 \
  'task_sequence.tasks=[door-open-v3]' task_sequence.limit=null train.epochs=60 train.bf16=true \
  train.channels_last=true train.curve_every=250 eval.stop_threshold=0.9 progress=false logger=none threads=1 \
  out_root=${OUT:-/tmp/ceiling_e60}
