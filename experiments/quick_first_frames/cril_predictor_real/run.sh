#!/bin/bash
# cril whose predictor learns from the new task's real transitions only (replay.predictor_data=real), seeds 0-4, two
# runs at a time, one thread each (experiments/two_lanes.sh).
# usage: run.sh OUT   (then: python -m crilx.report.record OUT/quick experiments/quick_first_frames/cril_predictor_real)
out=${1:?usage: run.sh OUT}
cd "$(git rev-parse --show-toplevel)"
experiments/two_lanes.sh "$out" 0,2,4 1,3 +method=cril replay.predictor_data=real
