#!/bin/bash
# reach alone, quick preset, seeds 0-5, five arms: the preset; lr 2e-3; lr 2e-3 with a cosine decay to 0 over each stage
# (train.lr_schedule=cosine); the policy's blur augmentation off; blur and random erasing off. Two runs at a time,
# one thread each; rerun to resume.
# usage: run.sh OUT   then, from the repository root, for each ARM:
#   .venv/bin/python -m crilx.report.record OUT/ARM experiments/ceiling/levers/reach_augment/ARM
#   .venv/bin/python experiments/ceiling/probes/arms.py reach-v3 LABEL=experiments/ceiling/levers/reach_augment/ARM ...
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
  for s in "$@"; do
    run $s preset
    run $s lr2e-3 train.lr=2.0e-3
    run $s cosine_lr2e-3 train.lr=2.0e-3 train.lr_schedule=cosine
    run $s noblur policy.augment.blur_p=0
    run $s noblur_noerase policy.augment.blur_p=0 policy.augment.erasing_p=0
  done
}
queue 0 2 4 > "$out/a.log" 2>&1 &
queue 1 3 5 > "$out/b.log" 2>&1 &
wait
