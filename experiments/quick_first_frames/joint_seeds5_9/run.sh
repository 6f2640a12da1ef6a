#!/bin/bash
# The offline model at the quick preset, five more seeds (5-9) beside the sweep's 0-4 in ../runs/joint/: one run at a
# time, one thread. With an override (e.g. "policy.hidden=[512,128]") and SEEDS, the same for an arm.
# usage: run.sh OUT [SEEDS [OVERRIDE...]]  (then: python -m crilx.report.record OUT/quick DEST)
out=${1:?usage: run.sh OUT [SEEDS [OVERRIDE...]]}
seeds=${2:-5,6,7,8,9}; shift; shift
cd "$(git rev-parse --show-toplevel)"
.venv/bin/crilx preset=quick threads=1 eval.workers=1 progress=false logger=none out_root="$out" "$@" seed="$seeds" \
    +method=joint -m
