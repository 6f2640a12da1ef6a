#!/bin/bash
# cril at the quick preset since e5bf709 with the predictor anchored to each episode's first frame and trained on
# noisy inputs (std 0.1): seeds 0-4, two runs at a time, one thread each (experiments/two_lanes.sh).
# usage: run.sh OUT   (then: python -m crilx.report.record OUT/quick experiments/quick_first_frames/cril_anchor)
out=${1:?usage: run.sh OUT}
cd "$(git rev-parse --show-toplevel)"
experiments/two_lanes.sh "$out" 0,2,4 1,3 +method=cril budget.predictor_anchor=true predictor.input_noise=0.1
