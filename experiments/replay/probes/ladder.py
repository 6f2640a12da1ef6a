"""cril's gap to rehearsal, taken apart: the headline and per-task success of runs that each replace one of cril's
parts by the real thing, read through the report's own loader and tables.

    python experiments/replay/probes/ladder.py rehearsal=DIR "rehearsal, cril's labels=DIR" \
        "cril, real first frames=DIR" cril=DIR

Each DIR holds runs (`*/seed=*/results.json`, complete ones only); the label `rehearsal` is the ratios' reference.
"""
import sys
from pathlib import Path

from crilx.report.collect import find_results, load_run
from crilx.report.readouts import headline, success_table

groups = {}
for arg in sys.argv[1:]:
    label, _, root = arg.rpartition("=")
    runs = [r for r in (load_run(p) for p in find_results(Path(root))) if r.complete]
    groups[label] = sorted(runs, key=lambda r: r.seed)
tasks = next(iter(groups.values()))[0].tasks
print(headline(groups))
print(success_table(groups, tasks))
