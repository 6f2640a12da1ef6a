"""The sweep's wall-time table: minutes per run (`spent.wall_seconds`), method by seed, and the summed run-minutes
over the two lanes the sweep runs (two runs at a time).

usage: python walls.py [RUNS]   (RUNS: a record folder of METHOD/seed=S/results.json; default: runs/ beside this)
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

METHODS = ("cril", "cril_vae", "dgr", "tdgr", "finetune", "rehearsal", "joint")


def walls(root: Path) -> dict[str, dict[int, float]]:
    out: dict[str, dict[int, float]] = {}
    for f in sorted(root.glob("*/seed=*/results.json")):
        run = json.loads(f.read_text())
        out.setdefault(run["method"], {})[int(run["seed"])] = run["spent"]["wall_seconds"] / 60
    return out


def table(w: dict[str, dict[int, float]]) -> str:
    seeds = sorted({s for m in w.values() for s in m})
    rows = ["| method | " + " | ".join(f"seed {s}" for s in seeds) + " | mean |",
            "| --- | " + " | ".join("---:" for _ in seeds) + " | ---: |"]
    for m in [m for m in METHODS if m in w] + sorted(set(w) - set(METHODS)):
        cells = [f"{w[m][s]:.1f}" if s in w[m] else "-" for s in seeds]
        rows.append(f"| {m} | " + " | ".join(cells) + f" | {sum(w[m].values()) / len(w[m]):.1f} |")
    total = sum(v for m in w.values() for v in m.values())
    n = sum(len(m) for m in w.values())
    rows.append(f"\nruns {n}, summed wall {total:.0f} run-min, /2 = {total / 2:.0f} min")
    return "\n".join(rows)


if __name__ == "__main__":
    root = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).parent / "runs"
    print(table(walls(root)))
