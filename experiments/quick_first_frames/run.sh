#!/bin/bash
# The quick sweep (`make sweep`: seven methods x five seeds, two runs at a time, one torch thread each) at the preset
# since e5bf709, whose first frames draw each episode's goal and object (data.env.forward_at_reset). The record was
# made in two calls of the same command, cril and rehearsal first (METHODS=cril,rehearsal), then the other five.
# usage: run.sh OUT   (rerun to resume: finished runs are skipped), then
#   python -m crilx.report.record OUT/quick experiments/quick_first_frames/runs
#   crilx-report experiments/quick_first_frames/runs --out experiments/quick_first_frames --readme README.md
exec make -C "$(git rev-parse --show-toplevel)" sweep OUT="${1:?usage: run.sh OUT}"
