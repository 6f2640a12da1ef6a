"""Generated blocks inside hand-written Markdown: a README keeps its prose, and its tables are rebuilt from the
record between `<!-- results:NAME -->` and `<!-- /results:NAME -->`, so no table in it is a hand copy."""

from __future__ import annotations

import re
from pathlib import Path

from crilx.io import atomic_write_text


def markers(name: str) -> tuple[str, str]:
    return f"<!-- results:{name} -->", f"<!-- /results:{name} -->"


def read_blocks(text: str) -> dict[str, str]:
    """Every block's NAME -> its contents (stripped), in the order they stand."""
    found = re.findall(r"<!-- results:(\S+) -->\n(.*?)<!-- /results:\1 -->", text, re.S)
    return {name: body.strip() for name, body in found}


def replace_block(text: str, name: str, body: str) -> str:
    """`text` with the block NAME's contents replaced by `body`; ValueError naming the markers if it has none."""
    start, end = markers(name)
    if start not in text or end not in text.split(start, 1)[-1]:
        raise ValueError(f"no block {start} ... {end}")
    head, rest = text.split(start, 1)
    _, tail = rest.split(end, 1)
    return f"{head}{start}\n{body.strip()}\n{end}{tail}"


def update_file(path: Path, name: str, body: str) -> None:
    """Replace the block NAME in the file at `path`, atomically; ValueError naming the file if it has none."""
    try:
        text = replace_block(path.read_text(), name, body)
    except ValueError as e:
        raise ValueError(f"{path} has {e}") from None
    atomic_write_text(path, text)
