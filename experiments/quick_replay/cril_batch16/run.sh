#!/bin/bash
# cril at the quick preset with the policy trained on batches of 16 (train.batch_size; the preset's is 32), seeds
# 0 and 1 so far, two runs at a time; rerun to resume, or give more seeds (e.g. run.sh OUT 0,2,4 1,3)
out=${1:?usage: run.sh OUT [SEEDS_A SEEDS_B]}
exec "$(git rev-parse --show-toplevel)/experiments/two_lanes.sh" "$out" "${2:-0}" "${3:-1}" +method=cril preset=quick \
  train.batch_size=16
