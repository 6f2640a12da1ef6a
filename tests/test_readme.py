"""The README's results tables are the committed record's: each `<!-- results:NAME -->` block holds exactly the
headline table that the report builds from `experiments/**/NAME/runs`, so a record that lands without its table
being rebuilt (or a table edited by hand) fails here."""

from pathlib import Path

import pytest

from crilx.report.blocks import read_blocks
from crilx.report.build import assemble, headline

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"


def blocks() -> list[tuple[str, str]]:
    return list(read_blocks(README.read_text()).items())


def record_of(name: str) -> Path:
    found = [p for p in (ROOT / "experiments").rglob(name) if (p / "runs").is_dir()]
    assert len(found) == 1, f"README block {name!r}: expected one experiments/**/{name}/runs, found {found}"
    return found[0] / "runs"


def test_readme_has_results_blocks():
    assert len(blocks()) >= 1


@pytest.mark.parametrize("name,body", blocks(), ids=[n for n, _ in blocks()])
def test_readme_block_is_its_record(name, body):
    rebuilt = headline(assemble(record_of(name)))
    assert body.strip() == rebuilt.strip(), (
        f"README block {name!r} differs from its record: run `crilx-report {record_of(name).relative_to(ROOT)} "
        f"--out {record_of(name).parent.relative_to(ROOT)} --readme README.md`"
    )
