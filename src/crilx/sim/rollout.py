"""One closed-loop episode in the discrete env, shared by the experts (collection) and the policy (evaluation)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from crilx.sim.actions import STOP
from crilx.sim.env import DiscreteEnv

# (env, frame (64, 64, 3) uint8) -> action index
ActFn = Callable[[DiscreteEnv, np.ndarray], int]


@dataclass(frozen=True)
class Episode:
    """frames: (T, 64, 64, 3) uint8, rendered before each decision; actions: (T,) int64."""

    frames: np.ndarray
    actions: np.ndarray
    success: bool
    seed: int

    @property
    def length(self) -> int:
        return int(len(self.actions))

    @property
    def end(self) -> str:
        """Why the episode ended: "success" (Meta-World's own flag), "stop" (the actor chose to stop before
        success) or "cap" (it ran out of moves)."""
        if self.success:
            return "success"
        return "stop" if len(self.actions) and int(self.actions[-1]) == STOP else "cap"


def rollout(
    env: DiscreteEnv, act: ActFn, seed: int, cap: int, on_reset: Callable[[DiscreteEnv], None] | None = None
) -> Episode:
    """Run until success, a stop decision, or `cap` moves.

    On success the frame reached is appended with the stop action, as in the
    paper's demonstrations, so every successful episode ends with STOP.
    """
    frame = env.reset(seed)
    if on_reset is not None:
        on_reset(env)
    frames: list[np.ndarray] = []
    actions: list[int] = []
    success = False
    for _ in range(cap):
        a = int(act(env, frame))
        frames.append(frame)
        actions.append(a)
        if a == STOP:
            break
        frame, success = env.step(a)
        if success:
            frames.append(frame)
            actions.append(STOP)
            break
    return Episode(np.stack(frames).astype(np.uint8), np.asarray(actions, np.int64), success, int(seed))
