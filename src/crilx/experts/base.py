"""The expert interface, its registry and the per-task step caps of the paper."""

from __future__ import annotations

from typing import Protocol

import numpy as np

from crilx.registry import Registry
from crilx.sim.env import DiscreteEnv


class Expert(Protocol):
    """A scripted policy in the 7-action space; `version` is part of the demonstration cache key."""

    version: str

    def reset(self, env: DiscreteEnv) -> None: ...

    def act(self, env: DiscreteEnv, frame: np.ndarray) -> int: ...


EXPERTS: Registry[Expert] = Registry("task")

# moves allowed per episode (the paper's caps); tasks not listed get DEFAULT_CAP
STEP_CAPS = {"reach-v3": 80, "button-press-v3": 80, "drawer-open-v3": 80, "door-open-v3": 200, "window-open-v3": 200}
DEFAULT_CAP = 100


def step_cap(task: str) -> int:
    return STEP_CAPS.get(task, DEFAULT_CAP)


def known_tasks() -> list[str]:
    return EXPERTS.names()


def make_expert(task: str) -> Expert:
    return EXPERTS.build(task)


def run_expert(env: DiscreteEnv, expert: Expert, seed: int, cap: int | None = None, perturb=None):
    """One expert episode on the reset drawn from `seed` (capped at the task's step cap); `perturb` as in
    `crilx.sim.rollout.rollout`."""
    from crilx.sim.rollout import rollout

    return rollout(env, expert.act, seed, cap if cap is not None else step_cap(env.task), on_reset=expert.reset,
                   perturb=perturb)
