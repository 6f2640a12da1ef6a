#!/bin/bash
# cril whose predictor learns from the new task's real transitions and the first 20 frames of each imagined trajectory
# (replay.predictor_data=early replay.predictor_depth=20), two runs at a time, one thread each (experiments/two_lanes.sh).
# The record holds seeds 0 and 1: `run.sh OUT 0 1`; all five: `run.sh OUT` (seeds 0,2,4 and 1,3).
# usage: run.sh OUT [SEEDS_A SEEDS_B]  (then: python -m crilx.report.record OUT/quick experiments/quick_first_frames/cril_predictor_early)
out=${1:?usage: run.sh OUT [SEEDS_A SEEDS_B]}
cd "$(git rev-parse --show-toplevel)"
experiments/two_lanes.sh "$out" "${2:-0,2,4}" "${3:-1,3}" +method=cril replay.predictor_data=early replay.predictor_depth=20
