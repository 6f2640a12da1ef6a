#!/bin/bash
# reach alone, quick preset, seeds 0-5: the policy's weights averaged with decay 0.995 (train.weight_average; the
# preset's is 0.99), beside the preset's arm of ../reach_augment/preset (../reach_lanes.sh).
# usage: run.sh OUT
out=${1:?usage: run.sh OUT}
exec "$(dirname "$0")/../reach_lanes.sh" "$out" "wa0.995 train.weight_average=0.995"
