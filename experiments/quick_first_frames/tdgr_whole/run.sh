#!/bin/bash
# tdgr with MoCoGAN on whole demonstrations (generator=mocogan_whole: the video critic sees each demonstration at 16
# evenly spaced frames, and the task bias is a bias video of four group means at each of the 16 phases), seeds 0-4,
# two runs at a time, one thread each (experiments/two_lanes.sh).
# usage: run.sh OUT   (then: python -m crilx.report.record OUT/quick experiments/quick_first_frames/tdgr_whole)
out=${1:?usage: run.sh OUT}
cd "$(git rev-parse --show-toplevel)"
experiments/two_lanes.sh "$out" 0,2,4 1,3 +method=tdgr generator=mocogan_whole
