"""A synthetic task family drawn in code: a white square moves to a red goal on a task-coloured background.

Each task has its own fixed goal corner and background colour, and the expert
moves along x, then y. The same square position therefore calls for different
moves in different tasks: a policy that forgets task 1 while learning task 2
measurably loses accuracy on it, while one that still sees the background colour
can keep both. A test bed for forgetting that learns in seconds.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crilx.sim.actions import STOP
from crilx.trajectories import Trajectories

STEP = 8  # pixels per move (and the size of the squares): large enough for a small CNN to see
SIZE = 64

# name -> (background colour, goal cell (x, y))
TASKS = {
    "synth-red": ((110, 30, 30), (1, 1)),
    "synth-green": ((30, 110, 30), (6, 6)),
    "synth-blue": ((30, 30, 110), (6, 1)),
    "synth-yellow": ((110, 110, 30), (1, 6)),
}


@dataclass
class SyntheticEnv:
    """The same reset/step interface as the Meta-World env, for closed-loop evaluation on synthetic tasks."""

    task: str

    def __post_init__(self) -> None:
        if self.task not in TASKS:
            raise ValueError(f"unknown synthetic task '{self.task}'; known: {', '.join(TASKS)}")
        self.colour, goal = TASKS[self.task]
        self.goal = np.asarray(goal, np.int64) * STEP
        self.pos = np.zeros(2, np.int64)

    def reset(self, seed: int) -> np.ndarray:
        rng = np.random.default_rng(seed)
        cells = SIZE // STEP
        self.pos = rng.integers(0, cells, 2) * STEP
        while np.abs(self.goal - self.pos).sum() < 3 * STEP:
            self.pos = rng.integers(0, cells, 2) * STEP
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
        for axis in (0, 1):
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
