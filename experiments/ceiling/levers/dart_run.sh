#!/usr/bin/env bash
# reach alone, 20 demonstrations, 30 epochs fp32: DART noise 0.2 and 0.1 beside the clean baseline
cd "$(git rev-parse --show-toplevel)"
export PYTHONPATH="$(git rev-parse --show-toplevel)"/src WANDB_SILENT=true
for n in 0.2 0.0 0.1; do
  .venv/bin/crilx-ceiling --demos 20 task_sequence.tasks=[reach-v3] task_sequence.limit=null train.epochs=30 \
    train.curve_every=50 data.dart_noise=$n threads=1 eval.workers=1 data.workers=1 progress=false out_root=multirun/ceil_dart/noise$n
done
