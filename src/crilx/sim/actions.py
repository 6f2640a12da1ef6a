"""The paper's discrete action space: stop, or a unit move along one axis."""

from __future__ import annotations

import numpy as np

NUM_ACTIONS = 7
STOP = 0
NAMES = ("stop", "+x", "-x", "+y", "-y", "+z", "-z")

# action index -> (dx, dy, dz); gripper effort is always 0
MOVES = np.array(
    [[0, 0, 0], [1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]],
    dtype=np.float64,
)


def from_move(move: np.ndarray) -> int:
    """Map a 3- or 4-d move (the paper's stored format; all zeros = stop) to an action index."""
    move = np.asarray(move, np.float64)[:3]
    if not np.any(move):
        return STOP
    axis = int(np.argmax(np.abs(move)))
    return 1 + 2 * axis + (0 if move[axis] > 0 else 1)
