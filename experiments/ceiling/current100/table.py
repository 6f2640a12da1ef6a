"""The ten tasks alone at the quick preset and experts of now, seed 0: the 20-demonstration runs as recorded in
../marker/runs (../height_first/runs for coffee-button and window-open, whose experts since move their height leg
first, version 2) beside the 100-demonstration runs of runs/. Writes ceiling.md here and prints it.

    python experiments/ceiling/current100/table.py
"""
from pathlib import Path

from crilx.io import atomic_write_text
from crilx.report.ceiling import collect, paper_order, table

here = Path(__file__).parent
height_first = {"coffee-button-v3", "window-open-v3"}
cells = [c for c in collect(here.parent / "marker" / "runs")
         if c.demos == 20 and c.seed == 0 and c.task not in height_first]
cells += [c for c in collect(here.parent / "height_first" / "runs")
          if c.demos == 20 and c.seed == 0 and c.task in height_first]
cells += [c for c in collect(here / "runs") if c.demos == 100]
text = table(cells, paper_order(c.task for c in cells))
atomic_write_text(here / "ceiling.md", text)
print(text)
