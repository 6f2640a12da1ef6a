#!/bin/bash
# The quick sweep (`make sweep`: seven methods x five seeds, two runs at a time, one torch thread each) with the
# policy trained on batches of 16 (train.batch_size: the quick preset's since the record was whole, 32 before) at the same 30 epochs.
# usage: run.sh OUT   (rerun to resume: finished runs are skipped), then
#   python -m crilx.report.record OUT/quick experiments/quick_batch16/runs
#   crilx-report experiments/quick_batch16/runs --out experiments/quick_batch16
exec make -C "$(git rev-parse --show-toplevel)" sweep OUT="${1:?usage: run.sh OUT}" ARGS=train.batch_size=16
