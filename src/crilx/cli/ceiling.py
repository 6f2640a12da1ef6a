"""`crilx-ceiling [--demos 20,100] [--table DIR] [OVERRIDES...]`: how well each task can be imitated on its own.

For every task of the configured sequence (preset, limit and all) and every demonstration count, a policy is
trained on that task alone (the `joint` method with one task, so the same budget rule, data and evaluation as a
continual run) and rolled out in the simulator. Runs go to `${out_root}/ceiling/<task>/demos=<N>/seed=<S>`; a
rerun skips the finished ones. With --table, each finished run's results.json is copied to
`<table>/runs/<task>/demos=<N>/seed=<S>/` and the table (ceiling.md, ceiling.json) is rebuilt from everything
recorded there, so calls with other counts or tasks add to one table, and the record alone reproduces it; a
`<!-- results:ceiling -->` block in TABLE/README.md is rebuilt with the table.
"""

from __future__ import annotations

import argparse
import logging
import sys
from collections.abc import Sequence
from pathlib import Path

from omegaconf import DictConfig

from crilx.cli.errors import path_error
from crilx.config import ConfigError, compose_config, tasks_of
from crilx.io import atomic_write_bytes, atomic_write_json, atomic_write_text
from crilx.report import blocks, ceiling
from crilx.report.collect import load_run
from crilx.validate import validate

PROG = "crilx-ceiling"
CEILING_BLOCK = "ceiling"
"""the block of TABLE/README.md that holds ceiling.md, rebuilt with it where the README has one"""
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


def plan(overrides: Sequence[str], counts: Sequence[int]) -> list[tuple[Path, DictConfig]]:
    """(run directory, config) of every single-task run, each validated before any of them starts."""
    base = compose_config([*overrides, "+method=joint"])
    runs = []
    for task in tasks_of(base):
        for n in counts:
            cfg = compose_config([*overrides, "+method=joint", f"task_sequence.tasks=[{task}]",
                                  "task_sequence.limit=null", f"data.train_episodes={n}", "sweep=ceiling"])
            validate(cfg)
            runs.append((Path(cfg.out_root) / "ceiling" / task / f"demos={n}" / f"seed={cfg.seed}", cfg))
    return runs


def _record(results: Path, table: Path, cell: ceiling.CeilingCell) -> None:
    """Copy a run's results.json into the table's record, leaving an identical copy alone."""
    dst = table / "runs" / cell.task / f"demos={cell.demos}" / f"seed={cell.seed}" / "results.json"
    data = results.read_bytes()
    if not dst.exists() or dst.read_bytes() != data:
        atomic_write_bytes(dst, data)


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
    from crilx.run import RunConflictError, train
    from crilx.runlock import RunInUseError

    for i, (run_dir, cfg) in enumerate(runs):
        log.info("ceiling %d/%d: %s, %d demonstrations -> %s", i + 1, len(runs), cfg.task_sequence.tasks[0],
                 cfg.data.train_episodes, run_dir)
        try:
            train(cfg, run_dir)
        except (RunConflictError, RunInUseError) as e:
            print(f"{PROG}: error: {e}", file=sys.stderr)
            return 2
        except OSError as e:
            line = path_error(e, {"out_root": cfg.out_root, "data.root": cfg.data.root})
            if line is None:
                raise
            print(f"{PROG}: error: {line}", file=sys.stderr)
            return 2
    order = list(dict.fromkeys(cfg.task_sequence.tasks[0] for _, cfg in runs))
    cells = [ceiling.cell_of(load_run(run_dir / "results.json")) for run_dir, _ in runs]
    if args.table is not None:
        for (run_dir, _), cell in zip(runs, cells):
            _record(run_dir / "results.json", args.table, cell)
        cells = ceiling.collect(args.table / "runs")
    text = ceiling.table(cells, ceiling.paper_order([*order, *(c.task for c in cells)]))
    print(text)
    if args.table is not None:
        atomic_write_text(args.table / "ceiling.md", text)
        atomic_write_json(args.table / "ceiling.json", ceiling.summary(cells))
        readme = args.table / "README.md"
        if readme.exists() and blocks.markers(CEILING_BLOCK)[0] in readme.read_text():
            blocks.update_file(readme, CEILING_BLOCK, text)
            log.info("updated the %s block of %s", CEILING_BLOCK, readme)
    return 0


if __name__ == "__main__":
    sys.exit(main())
