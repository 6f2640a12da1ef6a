"""The table of `goal_auxiliary.py`'s runs, pooled over seeds, written into `../README.md`'s goal_auxiliary block.

usage: python goal_auxiliary_summary.py [LINES]   (default out/goal_auxiliary.jsonl)
"""

from __future__ import annotations

import json
import math
import re
import sys
from collections import defaultdict
from pathlib import Path

HERE = Path(__file__).resolve().parent
NAMES = {
    ("frame", 0.0): "the paper's CNN (w = 0)",
    ("frame", 1.0): "+ goal output, w = 1",
    ("frame", 10.0): "+ goal output, w = 10",
    ("context", 10.0): "+ goal output, w = 10, and the episode's first frame",
    ("bottleneck", 10.0): "moves read from the goal output alone (bottleneck), w = 10",
    ("oracle", 0.0): "moves read from the true goal and gripper (oracle, no frame)",
}


def wilson(k: int, n: int, z: float = 1.96) -> tuple[float, float]:
    p, d = k / n, 1 + z * z / n
    centre, half = (p + z * z / (2 * n)) / d, z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return centre - half, centre + half


def mean(values: list[float]) -> float:
    return sum(values) / len(values)


def pair(rows: list[dict], get) -> str:
    got = [get(r) for r in rows]
    got = [g for g in got if g is not None]
    return " / ".join(f"{mean([g[i] for g in got]):.1f}" for i in (0, 1)) if got else "—"


def descent_error(r: dict):
    miss = r.get("offset_at_descent_cm_pred_xy_true_xy", {}).get("miss")
    return None if miss is None else miss["mean_abs_pred_minus_true"]


def closed_loop_error(r: dict):
    return r.get("closed_loop_offset_error_cm", {}).get("miss")


def table(rows: list[dict]) -> str:
    groups: dict[tuple[str, float], list[dict]] = defaultdict(list)
    for r in rows:
        groups[(r.get("input", "frame"), float(r["weight"]))].append(r)
    out = ["| reach policy | seeds | successes / episodes [95%] | successes a seed | accuracy | held-out frames: offset "
           "error x / y | closed loop, misses: offset error x / y | misses at the descent: offset error x / y | "
           "misses end x / y from the goal |",
           "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"]
    for key, name in NAMES.items():
        g = sorted(groups.get(key, []), key=lambda r: r["seed"])
        if not g:
            continue
        wins = [r["ends"]["success"] for r in g]
        total = 30 * len(g)
        no_output = key == ("frame", 0.0)  # its goal output is never trained: its errors say nothing
        out.append(
            f"| {name} | {g[0]['seed']}-{g[-1]['seed']} | {sum(wins)} / {total} ({sum(wins) / total:.2f}) "
            f"[{wilson(sum(wins), total)[0]:.2f}, {wilson(sum(wins), total)[1]:.2f}] | "
            f"{', '.join(map(str, wins))} | {mean([r['accuracy'] for r in g]):.3f} | "
            f"{'—' if no_output else pair(g, lambda r: (r['heldout_error_cm']['off_x'], r['heldout_error_cm']['off_y']))} | "
            f"{'—' if no_output else pair(g, closed_loop_error)} | {'—' if no_output else pair(g, descent_error)} | "
            f"{pair(g, lambda r: r.get('closed_loop_offset_error_cm', {}).get('miss_final_offset_cm'))} |")
    return "\n".join(out)


def main() -> None:
    lines = Path(sys.argv[1]) if len(sys.argv) > 1 else HERE / "out" / "goal_auxiliary.jsonl"
    text = table([json.loads(line) for line in lines.read_text().splitlines() if line.strip()])
    print(text)
    readme = HERE.parent / "README.md"
    old = readme.read_text()
    new = re.sub(r"(<!-- goal_auxiliary -->\n).*?(<!-- /goal_auxiliary -->)", lambda m: m[1] + text + "\n" + m[2],
                 old, flags=re.S)
    if new != old:
        tmp = readme.with_suffix(".md.tmp")
        tmp.write_text(new)
        tmp.replace(readme)


if __name__ == "__main__":
    main()
