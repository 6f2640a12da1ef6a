#!/bin/bash
# cril at the quick preset with eight bias images a task for the first-frame generator (budget.gan_task_bias_modes=8;
# the preset has four), seeds 0-4 in two lanes; rerun to resume.
# usage: run.sh OUT   (then: python -m crilx.report.record OUT/quick experiments/quick_replay/cril_modes8)
out=${1:?usage: run.sh OUT}
cd "$(git rev-parse --show-toplevel)"
exec experiments/two_lanes.sh "$out" 0,2,4 1,3 +method=cril budget.gan_task_bias_modes=8
