"""A synthetic task family drawn in code: a white square chases a red goal on a task-coloured background.

Tasks differ in background colour and in the expert's axis order (x then y, or
y then x), so two tasks give conflicting labels for the same layout: a policy
that forgets task 1 while learning task 2 measurably loses accuracy on it, which
makes the family a test bed for forgetting that runs in milliseconds.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crilx.sim.actions import STOP
from crilx.trajectories import Trajectories

STEP = 4  # pixels per move
SIZE = 64

TASKS = {
    "synth-red": ((110, 30, 30), "xy"),
    "synth-green": ((30, 110, 30), "yx"),
    "synth-blue": ((30, 30, 110), "xy"),
    "synth-yellow": ((110, 110, 30), "yx"),
}


@dataclass
class SyntheticEnv:
    """The same reset/step interface as the Meta-World env, for closed-loop evaluation on synthetic tasks."""

    task: str

    def __post_init__(self) -> None:
        if self.task not in TASKS:
            raise ValueError(f"unknown synthetic task '{self.task}'; known: {', '.join(TASKS)}")
        self.colour, self.order = TASKS[self.task]
        self.pos = np.zeros(2, np.int64)
        self.goal = np.zeros(2, np.int64)

    def reset(self, seed: int) -> np.ndarray:
        rng = np.random.default_rng(seed)
        cells = SIZE // STEP
        self.pos = rng.integers(1, cells - 1, 2) * STEP
        self.goal = rng.integers(1, cells - 1, 2) * STEP
        while np.abs(self.goal - self.pos).sum() < 6 * STEP:
            self.goal = rng.integers(1, cells - 1, 2) * STEP
        return self.render()

    @property
    def success(self) -> bool:
        return bool(np.all(self.pos == self.goal))

    def step(self, action: int) -> tuple[np.ndarray, bool]:
        if action != STOP:
            axis, sign = (action - 1) // 2, 1 if (action - 1) % 2 == 0 else -1
            if axis < 2:
                self.pos[axis] = np.clip(self.pos[axis] + sign * STEP, 0, SIZE - STEP)
        return self.render(), self.success

    def render(self) -> np.ndarray:
        img = np.empty((SIZE, SIZE, 3), np.uint8)
        img[:] = self.colour
        gx, gy = self.goal
        img[gy : gy + STEP, gx : gx + STEP] = (255, 40, 40)
        x, y = self.pos
        img[y + 1 : y + STEP - 1, x + 1 : x + STEP - 1] = (255, 255, 255)
        return img

    def close(self) -> None:
        pass


@dataclass
class SyntheticExpert:
    version: str = "1"

    def reset(self, env: SyntheticEnv) -> None:
        pass

    def act(self, env: SyntheticEnv, frame: np.ndarray) -> int:
        err = env.goal - env.pos
        for name in env.order:
            axis = 0 if name == "x" else 1
            if err[axis] != 0:
                return 1 + 2 * axis + (0 if err[axis] > 0 else 1)
        return STOP


def demonstrations(task: str, episodes: int, seed: int) -> Trajectories:
    """`episodes` expert episodes of a synthetic task, ending with the stop frame."""
    from crilx.data.seeds import episode_seed
    from crilx.sim.rollout import rollout

    env, expert = SyntheticEnv(task), SyntheticExpert()
    eps = [rollout(env, expert.act, episode_seed(seed, task, "demo", k), cap=64) for k in range(episodes)]
    return Trajectories.from_episodes([(e.frames, e.actions) for e in eps], 0)
