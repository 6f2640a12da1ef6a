"""The one rule for progress bars in the package: a live bar on a terminal, one line per phase elsewhere.

A tqdm bar redraws itself many times a second; on a terminal that is what it is for,
but when stderr is a file or a pipe (`make run 2> log`, CI, a cluster job) every redraw
is kept, and a run's log fills with hundreds of carriage-return fragments per phase.
So `progress_bar` gives a tqdm bar only when stderr is a terminal; otherwise it stays
quiet while the phase runs and writes a single line when it ends, with the step count,
the wall time and the last postfix set on it (for a training phase: its last losses).
"""

from __future__ import annotations

import sys
import time
from collections.abc import Iterable, Iterator
from typing import Any, Protocol, TypeVar

from tqdm.auto import tqdm

T = TypeVar("T")


class ProgressBar(Protocol[T]):
    """What callers use of a bar: iterate it and, now and then, show a few numbers beside it."""

    def __iter__(self) -> Iterator[T]: ...

    def set_postfix(self, **values: Any) -> None: ...


def progress_bar(
    iterable: Iterable[T],
    desc: str,
    enabled: bool = True,
    total: int | None = None,
    leave: bool = False,
    unit: str = "steps",
) -> ProgressBar[T]:
    """Wrap `iterable` for display: nothing when not `enabled`, a tqdm bar on a terminal, else one line at the end."""
    if enabled and not stderr_is_terminal():
        return PhaseLine(iterable, desc, total, unit)
    return tqdm(iterable, desc=desc, total=total, disable=not enabled, leave=leave)


class PhaseLine:
    """Iterates like a bar but writes one line to stderr when the iteration ends: `desc: 500 steps in 1.2 s (k=v)`.

    `n/total` replaces the count when the iteration stopped early (an exception, a `break`).
    """

    def __init__(self, iterable: Iterable[T], desc: str, total: int | None = None, unit: str = "steps") -> None:
        self.iterable = iterable
        self.desc = desc
        self.unit = unit
        self.total = total if total is not None else _length(iterable)
        self.postfix: dict[str, Any] = {}

    def set_postfix(self, **values: Any) -> None:
        self.postfix = values

    def __iter__(self) -> Iterator[T]:
        start, n = time.perf_counter(), 0
        try:
            for item in self.iterable:
                yield item
                n += 1
        finally:
            print(self._line(n, time.perf_counter() - start), file=sys.stderr, flush=True)

    def _line(self, n: int, seconds: float) -> str:
        count = f"{n}/{self.total}" if self.total is not None and self.total != n else str(n)
        extra = ", ".join(f"{k}={v}" for k, v in self.postfix.items())
        return f"{self.desc}: {count} {self.unit} in {seconds:.1f} s" + (f" ({extra})" if extra else "")


def _length(iterable: Iterable[Any]) -> int | None:
    try:
        return len(iterable)  # type: ignore[arg-type]
    except TypeError:
        return None


def stderr_is_terminal() -> bool:
    try:
        return sys.stderr is not None and sys.stderr.isatty()
    except (AttributeError, ValueError):  # replaced by an object without isatty, or closed
        return False
