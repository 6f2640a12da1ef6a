"""One line for a filesystem error on a path the user gave: the setting, the path, and what went wrong."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path


def path_error(e: OSError, settings: Mapping[str, str | Path | None]) -> str | None:
    """`SETTING=PATH: reason (file)` if `e` concerns a path at or under one of `settings` (setting -> path given).

    None when the error is about no path the user gave: that is a bug to show in full, not a usage error.
    """
    if e.filename is None:
        return None
    failed = Path(str(e.filename)).expanduser().absolute()
    for setting, given in settings.items():
        if given is None:
            continue
        root = Path(str(given)).expanduser().absolute()
        if failed == root or root in failed.parents:
            where = "" if failed == root else f" ({failed})"
            return f"{setting}={given}: {e.strerror or type(e).__name__}{where}"
    return None
