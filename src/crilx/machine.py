"""The machine a figure was measured on, as results and benchmarks record it.

The same run takes about twice as long on one kind of 2-core machine as on another (AVX2-only AMD EPYC against
AVX-512/AMX Intel Xeon) and gives different floating-point results, so a wall time or a score read without its
CPU model cannot be compared with another.
"""

from __future__ import annotations

import os
import platform
from pathlib import Path
from typing import Any

CPUINFO = Path("/proc/cpuinfo")
ISA = ("avx2", "avx512f", "avx512_bf16", "amx_bf16")


def _cpuinfo(path: Path) -> tuple[str | None, set[str]]:
    """(model name, flags) of the first processor in a /proc/cpuinfo-style file; (None, {}) where unreadable."""
    try:
        text = path.read_text()
    except OSError:
        return None, set()
    model, flags = None, set()
    for line in text.splitlines():
        key, _, value = line.partition(":")
        key = key.strip()
        if key == "model name" and model is None:
            model = value.strip()
        elif key == "flags" and not flags:
            flags = set(value.split())
    return model, flags


def describe(cpuinfo: Path = CPUINFO) -> dict[str, Any]:
    """CPU model, logical cores and the vector extensions that change speed and bf16 support."""
    model, flags = _cpuinfo(cpuinfo)
    return {"cpu": model or platform.processor() or platform.machine(), "cores": os.cpu_count(),
            "isa": [f for f in ISA if f in flags]}
