"""One process a run folder: a second process on the same run would interleave its logs and checkpoints.

The lock is `flock` on `run.lock` in the run folder, so the kernel drops it when its holder dies however it dies
(SIGKILL included), and no stale lock ever needs clearing by hand. The file keeps the holder's pid and host for
the message a second process gets.
"""

from __future__ import annotations

import fcntl
import os
import socket
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

LOCK_NAME = "run.lock"


class RunInUseError(RuntimeError):
    """Another live process is running the run in this folder."""


@contextmanager
def holding(run_dir: Path) -> Iterator[None]:
    """Hold `run_dir`'s lock for the block; RunInUseError at once (no waiting) if another process holds it."""
    run_dir.mkdir(parents=True, exist_ok=True)
    path = run_dir / LOCK_NAME
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.pread(fd, 200, 0).decode(errors="replace").strip() or "unknown"
            raise RunInUseError(f"{run_dir} is being run by another process ({holder}); wait for it to end, "
                                f"or stop it, then run the same command again to resume") from None
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"pid {os.getpid()} on {socket.gethostname()}".encode(), 0)
        yield
    finally:
        os.close(fd)  # closing the descriptor releases the lock
