#!/bin/bash
# Arms of reach alone at the quick preset, seeds 0-5 each, in two lanes (seeds 0, 2, 4 and 1, 3, 5; two runs at a time,
# one thread each); rerun to resume. Each ARM is one word: its name, then its overrides, e.g. "lr2e-3 train.lr=2.0e-3".
# usage: reach_lanes.sh OUT ARM...   then, from the repository root, for each arm NAME:
#   .venv/bin/python -m crilx.report.record OUT/NAME experiments/ceiling/levers/<folder>/NAME
#   .venv/bin/python experiments/ceiling/probes/arms.py reach-v3 LABEL=experiments/ceiling/levers/<folder>/NAME ...
usage="usage: reach_lanes.sh OUT ARM..."
out=${1:?$usage}; shift
[ $# -gt 0 ] || { echo "$usage" >&2; exit 2; }
cd "$(git rev-parse --show-toplevel)"
mkdir -p "$out"
export CRILX_DATA=${CRILX_DATA:-/work/data} OMP_NUM_THREADS=1 WANDB_SILENT=true
arms=("$@")
run() {  # seed name overrides...
  local s=$1 n=$2; shift 2
  .venv/bin/python -m crilx.cli.ceiling preset=quick "task_sequence.tasks=[reach-v3]" "$@" \
    threads=1 data.workers=1 eval.workers=1 progress=false logger=none seed="$s" out_root="$out/$n"
}
queue() {
  local spec s
  for spec in "${arms[@]}"; do
    for s in "$@"; do run "$s" $spec; done  # $spec unquoted: the name and its overrides as separate words
  done
}
queue 0 2 4 > "$out/a.log" 2>&1 &
queue 1 3 5 > "$out/b.log" 2>&1 &
wait
