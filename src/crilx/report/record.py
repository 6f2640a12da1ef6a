"""Copy a sweep's finished results into the committed record, so the report can be rebuilt from the repository.

`python -m crilx.report.record multirun/quick experiments/quick/runs` copies every complete run's results.json
(and, for seed 0 only, the replay pictures of its last replayed stage, which the report's replay figure shows:
about 0.7 MB a run, so one seed per method) to
DST/<method>/seed=<seed>/, atomically; a run already recorded with the same content is left alone. Checkpoints,
GIFs and logs stay behind: they are large and nothing in the report needs them.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

from crilx.io import atomic_write_bytes
from crilx.report.collect import ResultsError, find_replay, find_results, load_run


def record(src: Path, dst: Path, replay_seeds: tuple[int, ...] = (0,)) -> list[Path]:
    """Copy complete runs under src into dst; returns the results.json files written or updated."""
    written = []
    for path in find_results(src):
        try:
            run = load_run(path)
        except ResultsError:
            continue
        if not run.complete:
            continue
        target = Path(dst) / run.method / f"seed={run.seed}"
        files = [(path, target / "results.json")]
        img = find_replay(run) if run.seed in replay_seeds else None
        if img is not None:
            files += [(p, target / "replay" / img.path.parent.name / p.name)
                      for p in sorted(img.path.parent.glob("*.png"))]
        for s, d in files:
            data = s.read_bytes()
            if not d.exists() or d.read_bytes() != data:
                atomic_write_bytes(d, data)
                if d.name == "results.json":
                    written.append(d)
    return written


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m crilx.report.record", description=__doc__.splitlines()[0])
    p.add_argument("src", type=Path, help="a sweep directory (e.g. multirun/quick)")
    p.add_argument("dst", type=Path, help="the record (e.g. experiments/quick/runs)")
    args = p.parse_args(argv)
    if not args.src.is_dir():
        print(f"record: error: {args.src} is not a directory", file=sys.stderr)
        return 1
    written = record(args.src, args.dst)
    print(f"recorded {len(written)} new or changed runs in {args.dst}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
