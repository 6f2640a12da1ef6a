"""Registries of image models, keyed by the names config files use, and the roles they fill.

Each factory is called as `build(name, num_tasks=..., device=..., seed=..., **hyperparameters)`;
predictors also receive `num_actions`.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Protocol

import numpy as np
import torch

from crilx.registry import Registry
from crilx.trajectories import Trajectories

LogFn = Callable[[dict], None]


class FrameGenerator(Protocol):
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

    def state_dict(self) -> dict: ...

    def load_state_dict(self, state: dict) -> None: ...

    def memory_bytes(self) -> int: ...


class NextFramePredictor(Protocol):
    """An action- and task-conditioned model of the next frame."""

    def fit(
        self,
        src: np.ndarray,
        actions: np.ndarray,
        dst: np.ndarray,
        task_ids: np.ndarray,
        steps: int,
        batch_size: int,
        progress: bool = False,
        log: LogFn | None = None,
    ) -> dict:
        """src/dst (M, 64, 64, 3) uint8 consecutive frames, actions (M,), task_ids (M,)."""
        ...

    def step(self, frames: torch.Tensor, actions: torch.Tensor, task_ids: torch.Tensor) -> torch.Tensor:
        """frames (B, 3, 64, 64) float in [-1, 1] -> next frames, same shape and range."""
        ...

    def open_loop_error(self, trajs: Trajectories, horizons: tuple[int, ...] = (1, 5, 20)) -> dict: ...

    def state_dict(self) -> dict: ...

    def load_state_dict(self, state: dict) -> None: ...

    def memory_bytes(self) -> int: ...


GENERATORS: Registry[FrameGenerator] = Registry("generator")
PREDICTORS: Registry[NextFramePredictor] = Registry("predictor")
