"""`crilx-report DIR [--out OUT]`: build the report of every run found under DIR."""

from __future__ import annotations

import argparse
import logging
import sys
from collections.abc import Sequence
from pathlib import Path

from crilx.cli.errors import path_error
from crilx.report import DEFAULT_IDEAL_FALLBACK, NoResultsError, blocks, build_report

PROG = "crilx-report"


def parse_args(argv: Sequence[str] | None) -> argparse.Namespace:
    p = argparse.ArgumentParser(
        prog=PROG, description="Tables and figures of a sweep (every **/results.json under DIR)."
    )
    p.add_argument("dir", type=Path, help="a run or sweep directory")
    p.add_argument("--out", type=Path, default=None, help="where the report goes (default: DIR/report)")
    p.add_argument(
        "--ideal-fallback",
        default=DEFAULT_IDEAL_FALLBACK,
        metavar="METHOD",
        help="method whose last row stands in for alpha_ideal when no offline run exists (default: %(default)s)",
    )
    p.add_argument(
        "--readme",
        type=Path,
        default=None,
        metavar="FILE",
        help="also replace the block between '<!-- results:NAME -->' and '<!-- /results:NAME -->' in FILE "
        "(NAME: the --out folder's name) with the report's headline table",
    )
    return p.parse_args(argv)


def update_readme(readme: Path, out: Path) -> None:
    """Put the report's headline table into the README block named after the report folder."""
    body = (out / "headline.md").read_text().split("\n", 2)[2]
    blocks.update_file(readme, out.resolve().name, body)


def main(argv: Sequence[str] | None = None) -> int:
    args = parse_args(argv)
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(logging.Formatter(f"{PROG}: warning: %(message)s"))
    logger = logging.getLogger("crilx.report")
    logger.addHandler(handler)
    logger.propagate = False
    paths = {"DIR": args.dir, "--out": args.out, "--readme": args.readme}
    try:
        summary = build_report(args.dir, args.out, ideal_fallback=args.ideal_fallback)
    except NoResultsError as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        return 1
    except OSError as e:
        line = path_error(e, paths)
        if line is None:
            raise
        print(f"{PROG}: error: {line}", file=sys.stderr)
        return 1
    finally:
        logger.removeHandler(handler)
        logger.propagate = True
    print(f"wrote {len(summary.files)} files to {summary.out} ({summary.runs} runs, {len(summary.methods)} methods)")
    if args.readme is not None:
        try:
            update_readme(args.readme, summary.out)
        except OSError as e:
            print(f"{PROG}: error: {path_error(e, paths) or e}", file=sys.stderr)
            return 1
        except ValueError as e:
            print(f"{PROG}: error: {e}", file=sys.stderr)
            return 1
        print(f"updated the results block of {args.readme}")
    for line in summary.ideal_lines:
        print(line)
    if summary.missing:
        print("missing: " + "; ".join(summary.missing))
    return 0


if __name__ == "__main__":
    sys.exit(main())
