#!/bin/bash
# An arm of the quick preset: the method and overrides given, the seeds in two lanes (two runs at a time, one torch
# thread each, as `make sweep` runs them); rerun the same command to resume, finished runs are skipped.
# usage: experiments/two_lanes.sh OUT SEEDS_A SEEDS_B OVERRIDE...   e.g.
#   experiments/two_lanes.sh /work/runs/arm 0,2,4 1,3 +method=cril replay.labeller=learned
#   (then: python -m crilx.report.record OUT/quick experiments/<sweep>/<arm>)
usage="usage: two_lanes.sh OUT SEEDS_A SEEDS_B OVERRIDE..."
out=${1:?$usage}; a=${2:?$usage}; b=${3:?$usage}; shift 3
[ $# -gt 0 ] || { echo "$usage" >&2; exit 2; }
cd "$(git rev-parse --show-toplevel)"
mkdir -p "$out"
export CRILX_DATA=${CRILX_DATA:-/work/data} WANDB_SILENT=true
run() {
  local seeds=$1; shift
  .venv/bin/crilx seed="$seeds" "$@" threads=1 eval.workers=1 data.workers=1 progress=false logger=none \
    out_root="$out" -m
}
run "$a" "$@" > "$out/a.log" 2>&1 &
run "$b" "$@" > "$out/b.log" 2>&1 &
wait
