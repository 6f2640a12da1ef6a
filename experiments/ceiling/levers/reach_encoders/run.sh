#!/bin/bash
# reach alone, quick preset, seeds 0-5: the policy's encoder as CoordConv (policy=coordconv) and as keypoints
# (spatial softmax, policy=keypoints; stopped after seeds 0 and 1), beside the preset's CNN arm of
# ../reach_augment/preset (../reach_lanes.sh).
# usage: run.sh OUT
out=${1:?usage: run.sh OUT}
exec "$(dirname "$0")/../reach_lanes.sh" "$out" "coordconv policy=coordconv" "keypoints policy=keypoints"
