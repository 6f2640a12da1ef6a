"""Worker processes that also start from inside a launcher's own workers (Hydra's joblib launcher).

A spawned child replays its parent's *global* start method before running. Inside
a joblib (loky) worker that method is "loky", which the standard library's children
cannot set, so every pool started there dies at birth. The global method of such a
worker is therefore reset to "spawn" first; a normal process is left as it is.
"""

from __future__ import annotations

import multiprocessing as mp
from multiprocessing.context import BaseContext

_STDLIB = ("spawn", "fork", "forkserver")


def spawn_context() -> BaseContext:
    if mp.get_start_method(allow_none=True) not in (None, *_STDLIB):
        mp.set_start_method("spawn", force=True)
    return mp.get_context("spawn")
