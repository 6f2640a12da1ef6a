"""Reset seeds derived from names, so every process and every run draws the same scenes.

Evaluation resets use another purpose than the demonstrations, so that a policy is
never scored on the very scenes it was trained on.
"""

from __future__ import annotations

import hashlib

import numpy as np


def stable_hash(text: str) -> int:
    """A 32-bit hash of `text` that is the same in every process (Python's `hash` is salted per process)."""
    return int.from_bytes(hashlib.sha256(text.encode()).digest()[:4], "little")


def episode_seed(base_seed: int, task: str, purpose: str, index: int) -> int:
    """The reset seed of episode `index` of `task` for `purpose`.

    Purposes in use: "demo" (demonstrations), "eval" (closed-loop evaluation), "check"
    (expert checks). The result fits in 32 bits, as Meta-World's seeding requires.
    """
    if not purpose:
        raise ValueError("a seed purpose is required")
    if base_seed < 0 or index < 0:
        raise ValueError("base_seed and index must be non-negative")
    ss = np.random.SeedSequence([int(base_seed), stable_hash(task), stable_hash(purpose), int(index)])
    return int(ss.generate_state(1, dtype=np.uint32)[0])
