#!/bin/bash
# reach alone, quick preset, seeds 0-5: the policy trained on batches of 16 (train.batch_size; the preset's is 32) at
# the same 30 epochs, so twice the updates over the same samples, beside the preset's arm of ../reach_augment/preset
# (../reach_lanes.sh).
# usage: run.sh OUT
out=${1:?usage: run.sh OUT}
exec "$(dirname "$0")/../reach_lanes.sh" "$out" "batch16 train.batch_size=16"
