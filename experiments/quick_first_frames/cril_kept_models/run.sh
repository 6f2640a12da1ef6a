#!/bin/bash
# cril whose earlier tasks are each imagined with the policy and the predictor as they were at the end of that task's
# own stage (replay.labeller=learned replay.predictor_weights=learned), two runs at a time, one thread each
# (experiments/two_lanes.sh); seeds 0,2,4 and 1,3 unless given.
# usage: run.sh OUT [SEEDS_A SEEDS_B]  (then: python -m crilx.report.record OUT/quick experiments/quick_first_frames/cril_kept_models)
out=${1:?usage: run.sh OUT [SEEDS_A SEEDS_B]}
cd "$(git rev-parse --show-toplevel)"
experiments/two_lanes.sh "$out" "${2:-0,2,4}" "${3:-1,3}" +method=cril replay.labeller=learned replay.predictor_weights=learned
