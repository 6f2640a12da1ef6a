#!/bin/bash
# tdgr with MoCoGAN on whole demonstrations and one bias video a task (budget.video_span=whole,
# generator.task_bias_modes=1), seeds 0-4, two runs at a time, one thread each (experiments/two_lanes.sh).
# usage: run.sh OUT   (then: python -m crilx.report.record OUT/quick experiments/quick_first_frames/tdgr_whole_m1)
out=${1:?usage: run.sh OUT}
cd "$(git rev-parse --show-toplevel)"
experiments/two_lanes.sh "$out" 0,2 1,3,4 +method=tdgr budget.video_span=whole generator.task_bias_modes=1
