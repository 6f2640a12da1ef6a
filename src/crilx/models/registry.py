"""The roles image models fill, and one registry per role, keyed by the names config files use.

A role is a protocol (what a replay strategy may call), the registry of the models that
fill it, and the config group that picks one. The `generator` group picks from two roles,
frame generators and trajectory generators, and each of its names belongs to exactly one;
a strategy declares the roles it needs (`needs`) and validation pairs them up.

Each factory is called as `build(name, num_tasks=..., device=..., seed=..., **hyperparameters)`;
predictors also receive `num_actions`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np
import torch

from crilx.registry import Registry
from crilx.trajectories import Trajectories

LogFn = Callable[[dict], None]


class Kept(Protocol):
    """What every trainable model shares: its whole state, to resume, and what it keeps between tasks.

    The one rule for every generator, frame or trajectory: a `fit` step is one critic update (for a GAN;
    one optimiser update for a VAE) on `batch_size` real frames, and `memory_bytes` counts everything kept
    between tasks to go on training (networks, EMA copies, critics; not optimiser moments)."""

    def state_dict(self) -> dict: ...

    def load_state_dict(self, state: dict) -> None: ...

    def memory_bytes(self) -> int: ...


class FrameGenerator(Kept, Protocol):
    """A task-conditional model of single frames; trained again after each task on real + replayed frames."""

    def fit(
        self,
        frames: np.ndarray,
        task_ids: np.ndarray,
        steps: int,
        batch_size: int,
        progress: bool = False,
        log: LogFn | None = None,
    ) -> dict:
        """frames (N, 64, 64, 3) uint8, task_ids (N,) int; continues the same model; returns a summary."""
        ...

    def sample(self, n: int, task_id: int) -> np.ndarray:
        """(n, 64, 64, 3) uint8 frames of task `task_id`."""
        ...


class TrajectoryGenerator(Kept, Protocol):
    """A task-conditional model of whole frame sequences (a video generator); trained again after each task."""

    def fit(
        self,
        trajs: Trajectories,
        steps: int,
        batch_size: int,
        progress: bool = False,
        log: LogFn | None = None,
    ) -> dict:
        """Continues the same model on the episodes of `trajs` (real and replayed); returns a summary."""
        ...

    def sample_trajectories(self, n: int, task_id: int, lengths: np.ndarray | Sequence[int]) -> list[np.ndarray]:
        """n trajectories of task `task_id`; the i-th is (lengths[i], 64, 64, 3) uint8."""
        ...


class NextFramePredictor(Kept, Protocol):
    """An action- and task-conditioned model of the next frame."""

    def fit(self, trajs: Trajectories, steps: int, batch_size: int, progress: bool = False,
            log: LogFn | None = None) -> dict:
        """Learn from the transitions between consecutive frames of each episode (the move executed between
        them, the episode's task); a predictor trained on multi-step rollouts chains them within an episode."""
        ...

    def step(self, frames: torch.Tensor, actions: torch.Tensor, task_ids: torch.Tensor,
             first: torch.Tensor | None = None, moved: torch.Tensor | None = None) -> torch.Tensor:
        """frames (B, 3, 64, 64) float in [-1, 1] -> next frames, same shape and range; `first` (like `frames`):
        each episode's first frame, which a predictor may anchor what does not move to; `moved` (B, 3): the net
        move since the first frame, this action included (`crilx.sim.actions.MOVES` summed), which a predictor
        may draw the arm's place from."""
        ...

    def open_loop_error(self, trajs: Trajectories, horizons: tuple[int, ...] = (1, 5, 20)) -> dict: ...


FRAME_GENERATORS: Registry[FrameGenerator] = Registry("frame generator")
TRAJECTORY_GENERATORS: Registry[TrajectoryGenerator] = Registry("trajectory generator")
PREDICTORS: Registry[NextFramePredictor] = Registry("predictor")


@dataclass(frozen=True, eq=False)
class Role:
    """A part a replay strategy may need: what it must do, where its models are registered, which group picks one."""

    title: str  # in messages: "a frame generator"
    protocol: type
    registry: Registry
    group: str  # the config group whose `name` picks the model

    def __repr__(self) -> str:
        return f"Role({self.title})"


FRAME_GENERATOR = Role("frame generator", FrameGenerator, FRAME_GENERATORS, "generator")
TRAJECTORY_GENERATOR = Role("trajectory generator", TrajectoryGenerator, TRAJECTORY_GENERATORS, "generator")
PREDICTOR = Role("next-frame predictor", NextFramePredictor, PREDICTORS, "predictor")
ROLES: tuple[Role, ...] = (FRAME_GENERATOR, TRAJECTORY_GENERATOR, PREDICTOR)
