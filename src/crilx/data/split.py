"""A fixed, seeded split of a task's episodes into training and held-out ones."""

from __future__ import annotations

import numpy as np


def split_episodes(num_episodes: int, heldout: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """(train ids, held-out ids), each sorted; the same for the same arguments in every process."""
    if heldout < 0 or heldout >= num_episodes:
        raise ValueError(f"heldout={heldout} must be >= 0 and < the number of episodes ({num_episodes})")
    perm = np.random.default_rng(seed).permutation(num_episodes)
    return np.sort(perm[heldout:]).astype(np.int64), np.sort(perm[:heldout]).astype(np.int64)
