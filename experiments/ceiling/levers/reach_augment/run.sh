#!/bin/bash
# reach alone, quick preset, seeds 0-5, five arms: the preset; lr 2e-3; lr 2e-3 with a cosine decay to 0 over each stage
# (train.lr_schedule=cosine); the policy's blur augmentation off; blur and random erasing off (../reach_lanes.sh).
# usage: run.sh OUT
out=${1:?usage: run.sh OUT}
exec "$(dirname "$0")/../reach_lanes.sh" "$out" "preset" "lr2e-3 train.lr=2.0e-3" \
  "cosine_lr2e-3 train.lr=2.0e-3 train.lr_schedule=cosine" "noblur policy.augment.blur_p=0" \
  "noblur_noerase policy.augment.blur_p=0 policy.augment.erasing_p=0"
