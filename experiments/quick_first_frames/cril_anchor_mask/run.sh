#!/bin/bash
# cril at the quick preset since e5bf709 with the anchored predictor of ../cril_anchor (first frame blended back in,
# inputs noised at std 0.1) and its mask taught where the target is the first frame (predictor.anchor_mask_weight):
# seeds 0-4, two runs at a time, one thread each (experiments/two_lanes.sh).
# usage: run.sh OUT [WEIGHT]   (then: python -m crilx.report.record OUT/quick experiments/quick_first_frames/cril_anchor_mask)
out=${1:?usage: run.sh OUT [WEIGHT]}
weight=${2:-1.0}
cd "$(git rev-parse --show-toplevel)"
export PYTHONPATH="$PWD/src${PYTHONPATH:+:$PYTHONPATH}"  # this checkout's code, whichever checkout's .venv it runs in
experiments/two_lanes.sh "$out" 0,2,4 1,3 +method=cril budget.predictor_anchor=true predictor.input_noise=0.1 \
  predictor.anchor_mask_weight="$weight"
