"""The paper's expert scheme: visit waypoints one at a time, correcting x, then y, then z.

A waypoint's target is a function of the simulator state, so that it can follow a
moving object (a drawer handle being pulled, a puck being pushed).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from crilx.sim.actions import STOP
from crilx.sim.env import DiscreteEnv

Target = Callable[[DiscreteEnv], np.ndarray]

_AXIS = {"x": 0, "y": 1, "z": 2}


@dataclass(frozen=True)
class Waypoint:
    """Move the tool-centre point to `target(env)`, fixing axes in `order` to within `tol` metres."""

    target: Target
    order: str = "xyz"
    tol: float = 0.01


def axis_move(position: np.ndarray, target: np.ndarray, order: str = "xyz", tol: float = 0.01) -> int | None:
    """The discrete action that reduces the first axis (in `order`) still off by more than `tol`; None when there."""
    err = np.asarray(target, np.float64) - np.asarray(position, np.float64)
    for name in order:
        axis = _AXIS[name]
        if abs(err[axis]) > tol:
            return 1 + 2 * axis + (0 if err[axis] > 0 else 1)
    return None


@dataclass
class WaypointExpert:
    """Base for scripted experts: subclasses return their waypoints from `plan(env)` at reset.

    The expert says STOP when the last waypoint is reached; collection keeps an episode
    only if Meta-World reported success before that.
    """

    version: str = "1"
    _plan: list[Waypoint] = field(default_factory=list, init=False, repr=False)
    _i: int = field(default=0, init=False, repr=False)

    def plan(self, env: DiscreteEnv) -> list[Waypoint]:
        raise NotImplementedError

    def reset(self, env: DiscreteEnv) -> None:
        self._plan = self.plan(env)
        self._i = 0

    def act(self, env: DiscreteEnv, frame: np.ndarray) -> int:
        while self._i < len(self._plan):
            wp = self._plan[self._i]
            a = axis_move(env.tcp, wp.target(env), wp.order, wp.tol)
            if a is not None:
                return a
            self._i += 1
        return STOP
