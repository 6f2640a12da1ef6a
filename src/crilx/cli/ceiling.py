"""`crilx-ceiling [--demos 20,100] [--table DIR] [OVERRIDES...]`: how well each task can be imitated on its own.

For every task of the configured sequence (preset, limit and all) and every demonstration count, a policy is
trained on that task alone (the `joint` method with one task, so the same budget rule, data and evaluation as a
continual run) and rolled out in the simulator. Runs go to `${out_root}/ceiling/<task>/demos=<N>/seed=<S>`; a
rerun skips the finished ones. With --table, each finished run's results.json is copied to
`<table>/runs/<task>/demos=<N>/seed=<S>/` and the table (ceiling.md, ceiling.json) is rebuilt from everything
recorded there, so calls with other counts or tasks add to one table, and the record alone reproduces it.
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
from collections.abc import Sequence
from pathlib import Path

from crilx.cli.errors import path_error
from crilx.config import ConfigError, compose_config, tasks_of
from crilx.io import atomic_write_json, atomic_write_text
from crilx.report import ceiling
from crilx.validate import validate

PROG = "crilx-ceiling"
log = logging.getLogger("crilx")


def parse_args(argv: Sequence[str] | None) -> argparse.Namespace:
    p = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0])
    p.add_argument("--demos", default="20", help="comma-separated demonstration counts (default: %(default)s)")
    p.add_argument("--table", type=Path, default=None,
                   help="record the runs under TABLE/runs and write TABLE/ceiling.md and ceiling.json from the record")
    p.add_argument("overrides", nargs="*", help="crilx config overrides, e.g. preset=quick task_sequence.limit=null")
    return p.parse_intermixed_args(argv)


def _counts(text: str) -> list[int]:
    try:
        counts = [int(x) for x in text.split(",") if x.strip()]
    except ValueError:
        counts = []
    if not counts or min(counts) < 1:
        raise ConfigError(f"--demos {text} is invalid; allowed: comma-separated counts >= 1, e.g. 20,100")
    return counts


def plan(overrides: Sequence[str], counts: Sequence[int]) -> list[tuple[Path, list[str]]]:
    """(run directory, overrides) of every single-task run, validated before any of them starts."""
    base = compose_config([*overrides, "+method=joint"])
    runs = []
    for task in tasks_of(base):
        for n in counts:
            ov = [*overrides, "+method=joint", f"task_sequence.tasks=[{task}]", "task_sequence.limit=null",
                  f"data.train_episodes={n}", "sweep=ceiling"]
            cfg = compose_config(ov)
            validate(cfg)
            runs.append((Path(cfg.out_root) / "ceiling" / task / f"demos={n}" / f"seed={cfg.seed}", ov))
    return runs


def main(argv: Sequence[str] | None = None) -> int:
    args = parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="[%(asctime)s] %(message)s")
    try:
        runs = plan(args.overrides, _counts(args.demos))
    except ConfigError as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        return 2
    except Exception as e:  # Hydra's composition errors
        print(f"{PROG}: error: {str(e).splitlines()[0]}", file=sys.stderr)
        return 2
    from crilx.run import train

    order = []
    for i, (run_dir, ov) in enumerate(runs):
        cfg = compose_config(ov)
        order.append(cfg.task_sequence.tasks[0])
        log.info("ceiling %d/%d: %s, %d demonstrations -> %s", i + 1, len(runs), order[-1],
                 cfg.data.train_episodes, run_dir)
        try:
            train(cfg, run_dir)
        except OSError as e:
            line = path_error(e, {"out_root": cfg.out_root, "data.root": cfg.data.root})
            if line is None:
                raise
            print(f"{PROG}: error: {line}", file=sys.stderr)
            return 2
    cells = [ceiling.cell_of(json.loads((d / "results.json").read_text())) for d, _ in runs]
    if args.table is not None:
        for (run_dir, _), cell in zip(runs, cells):
            dst = args.table / "runs" / cell.task / f"demos={cell.demos}" / f"seed={cell.seed}" / "results.json"
            atomic_write_text(dst, (run_dir / "results.json").read_text())
        cells = ceiling.collect(args.table / "runs")
        order = [*order, *(c.task for c in cells)]
    text = ceiling.table(cells, list(dict.fromkeys(order)))
    print(text)
    if args.table is not None:
        atomic_write_text(args.table / "ceiling.md", text)
        atomic_write_json(args.table / "ceiling.json", ceiling.summary(cells))
    return 0


if __name__ == "__main__":
    sys.exit(main())
