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
    """frames: (T, 64, 64, 3) uint8, rendered before each decision; actions: (T,) int64, the actor's decisions
    (the labels); moves: (T,) int64, what was executed where a perturbation replaced some decisions (DART),
    else None."""

    frames: np.ndarray
    actions: np.ndarray
    success: bool
    seed: int
    moves: np.ndarray | None = None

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
    env: DiscreteEnv, act: ActFn, seed: int, cap: int, on_reset: Callable[[DiscreteEnv], None] | None = None,
    perturb: Callable[[int], int] | None = None,
) -> Episode:
    """Run until success, a stop decision, or `cap` moves.

    On success the frame reached is appended with the stop action, as in the
    paper's demonstrations, so every successful episode ends with STOP.
    `perturb` maps each move decision to the move executed (a stop is never perturbed); the decisions stay
    the episode's actions and the executed moves are kept beside them.
    """
    frame = env.reset(seed)
    if on_reset is not None:
        on_reset(env)
    frames: list[np.ndarray] = []
    actions: list[int] = []
    moves: list[int] = []
    success = False
    for _ in range(cap):
        a = int(act(env, frame))
        frames.append(frame)
        actions.append(a)
        moves.append(a if a == STOP or perturb is None else int(perturb(a)))
        if a == STOP:
            break
        frame, success = env.step(moves[-1])
        if success:
            frames.append(frame)
            actions.append(STOP)
            moves.append(STOP)
            break
    executed = None if perturb is None else np.asarray(moves, np.int64)
    return Episode(np.stack(frames).astype(np.uint8), np.asarray(actions, np.int64), success, int(seed), executed)
