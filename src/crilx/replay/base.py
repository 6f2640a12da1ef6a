"""The replay-strategy interface, and the registry that maps `replay.name` to a strategy.

A strategy hands the loop labelled replay of earlier tasks *before* task t is
trained, and updates its own models (generator, predictor, buffer) *after*, on
the mix of task t's real data and that replay. The loop never asks which
strategy it has; what differs between methods is declared here as data, and
each strategy class declares the roles of the models it builds (`needs`), which
`crilx.validate` holds against the chosen generator and predictor before any work.

A strategy is built as `cls(cfg=..., num_tasks=..., device=..., seed=..., **settings)`, with
settings the keys of its `conf/replay/NAME.yaml` other than `name` (typed by its schema).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

import torch
from omegaconf import DictConfig, OmegaConf

from crilx.models.registry import Role
from crilx.registry import Registry
from crilx.train.fit_cache import FitCache
from crilx.trajectories import Trajectories


@dataclass
class StageContext:
    """What a strategy may know about the stage it is asked about.

    stage: 0-based index of the stage (= task index in a continual run)
    tasks: task indices trained in this stage (one in a continual run; all for an offline run)
    num_tasks: length of the task sequence (size of the task one-hot codes)
    policy: the current policy; in `before_task` it is the policy after the previous stage
    """

    stage: int
    tasks: list[int]
    task_names: list[str]
    num_tasks: int
    policy: torch.nn.Module
    device: torch.device
    seed: int
    diag_dir: Path
    new_episodes: int = 0  # training demonstrations per task of this stage: replay this many per earlier task
    last: bool = False  # no stage follows: models updated now would never replay anything
    progress: bool = False
    log: Callable[[dict], None] = field(default=lambda d: None)
    heldout: Callable[[int], Trajectories] | None = None  # held-out real data of a task in `tasks` (diagnostics only)
    fits: FitCache = field(default_factory=lambda: FitCache(None))  # a model's fit made once (crilx.train.fit_cache)

    @property
    def held(self) -> int:
        """Tasks learned once this stage is done: what a replay model fitted after it must hold."""
        return self.stage + len(self.tasks)


class ReplayStrategy(Protocol):
    needs: tuple[Role, ...]  # the roles of the models it builds, at most one per config group (generator, predictor)
    keeps_real_data: bool  # it stores real demonstrations between stages (rehearsal, joint)
    offline: bool  # one stage over all tasks at once instead of one stage per task

    def before_task(self, ctx: StageContext) -> Trajectories: ...

    def after_task(self, ctx: StageContext, real: Trajectories, mixed: Trajectories) -> dict[str, dict]:
        """Update the strategy's models; returns what each model spent ({name: {updates, samples, seconds}}).

        `mixed` is the stage's training set as the policy saw it, the new task's real demonstrations followed by
        the replay: a replay model learns from the same set, so the stage's frames exist once, not twice.
        """
        ...

    def state_dict(self) -> dict[str, Any]: ...

    def load_state_dict(self, state: dict[str, Any]) -> None: ...

    def memory_bytes(self) -> int: ...


# factories take (cfg: DictConfig of the whole run, num_tasks, device, seed)
REPLAYS: Registry[Callable[..., ReplayStrategy]] = Registry("replay")


def build_replay(cfg: DictConfig, num_tasks: int, device: torch.device, seed: int) -> ReplayStrategy:
    settings = {k: v for k, v in OmegaConf.to_container(cfg.replay, resolve=True).items() if k != "name"}
    return REPLAYS.build(cfg.replay.name, cfg=cfg, num_tasks=num_tasks, device=device, seed=seed, **settings)
