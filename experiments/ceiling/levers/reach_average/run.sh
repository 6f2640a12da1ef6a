#!/bin/bash
# reach alone, quick preset, seeds 0-5: the policy's weights averaged with decay 0.995 (train.weight_average; the
# preset's is 0.99), beside the preset's arm of ../reach_augment/preset. Two runs at a time, one thread each; rerun to resume.
# usage: run.sh OUT   then, from the repository root, for each ARM:
#   .venv/bin/python -m crilx.report.record OUT/ARM experiments/ceiling/levers/reach_average/ARM
#   .venv/bin/python experiments/ceiling/probes/arms.py reach-v3 LABEL=experiments/ceiling/levers/reach_average/ARM ...
out=${1:?usage: run.sh OUT}
cd "$(git rev-parse --show-toplevel)"
mkdir -p "$out"
export CRILX_DATA=${CRILX_DATA:-/work/data} OMP_NUM_THREADS=1 WANDB_SILENT=true
run() {  # seed arm overrides...
  s=$1; n=$2; shift 2
  .venv/bin/python -m crilx.cli.ceiling preset=quick "task_sequence.tasks=[reach-v3]" "$@" \
    threads=1 data.workers=1 eval.workers=1 progress=false logger=none seed=$s out_root="$out/$n"
}
queue() {
  for s in "$@"; do run $s wa0.995 train.weight_average=0.995; done
}
queue 0 2 4 > "$out/a.log" 2>&1 &
queue 1 3 5 > "$out/b.log" 2>&1 &
wait
