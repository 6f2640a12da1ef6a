#!/bin/bash
# cril whose earlier tasks are each imagined with the predictor as it was at the end of that task's own stage and
# labelled by the previous policy (replay.predictor_weights=learned), two runs at a time, one thread each
# (experiments/two_lanes.sh); seeds 0,2,4 and 1,3 unless given. Beside ../cril_kept_models/ on one machine, pass
# fit_cache=THAT_OUT/.fit_cache after the seeds' place is taken by the defaults: the first two stages are the same fits.
# usage: run.sh OUT [SEEDS_A SEEDS_B [OVERRIDE...]]  (then: python -m crilx.report.record OUT/quick experiments/quick_first_frames/cril_predictor_learned)
out=${1:?usage: run.sh OUT [SEEDS_A SEEDS_B [OVERRIDE...]]}
a=${2:-0,2,4}; b=${3:-1,3}; shift; shift; shift
cd "$(git rev-parse --show-toplevel)"
experiments/two_lanes.sh "$out" "$a" "$b" +method=cril replay.predictor_weights=learned "$@"
