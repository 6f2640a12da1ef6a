"""A fixed, seeded split of a task's episodes into training and held-out ids.

The held-out episodes score accuracy and are never trained on; the split depends only on
its arguments, so every method and every run of a seed evaluates on the same episodes.
"""

from __future__ import annotations

import numpy as np


def split_episodes(num_episodes: int, heldout: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """(training ids, held-out ids), each sorted int64; every episode id lands in exactly one."""
    if num_episodes <= 0:
        raise ValueError(f"need at least one episode to split, got {num_episodes}")
    if heldout < 0:
        raise ValueError(f"held-out episodes must be non-negative, got {heldout}")
    if heldout >= num_episodes:
        raise ValueError(f"cannot hold out {heldout} of {num_episodes} episodes: none would be left to train on")
    perm = np.random.default_rng(np.random.SeedSequence([int(seed), num_episodes, heldout])).permutation(num_episodes)
    return np.sort(perm[heldout:]).astype(np.int64), np.sort(perm[:heldout]).astype(np.int64)
