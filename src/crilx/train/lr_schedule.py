"""The policy's learning rate through one fit: a factor of `train.lr` for each of the fit's updates.

Why a schedule: at the quick preset's 30 epochs reach alone reads 0.79 at lr 1e-3 and 0.91 at 2e-3, while rehearsal
loses reach at 2e-3 (experiments/ceiling/, experiments/quick_replay/NOTES.md): a larger step gets further in the
same updates, and its last updates are the ones a continual stage ends on. A cosine decay to zero keeps the large
early steps and ends each stage with small ones. Every fit (every stage) starts the schedule again, so a stage is
scheduled alike whatever came before it.
"""

from __future__ import annotations

import math
from collections.abc import Callable

Schedule = Callable[[int, int], float]  # (update index in the fit, updates in the fit) -> factor of the base lr


def constant(step: int, steps: int) -> float:
    """The base learning rate throughout: the trainer as it always was."""
    return 1.0


def cosine(step: int, steps: int) -> float:
    """Half a cosine from the base rate at the fit's first update to zero after its last (no warm-up)."""
    return 0.5 * (1.0 + math.cos(math.pi * step / max(steps, 1)))


LR_SCHEDULES: dict[str, Schedule] = {"constant": constant, "cosine": cosine}


def schedule(name: str) -> Schedule:
    if name not in LR_SCHEDULES:
        raise ValueError(f"lr schedule '{name}' is unknown; allowed: {', '.join(LR_SCHEDULES)}")
    return LR_SCHEDULES[name]
