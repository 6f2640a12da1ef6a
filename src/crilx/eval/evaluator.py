"""After each stage: held-out accuracy of every learned task (a row of R) and closed-loop success (a row of S)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch

from crilx.eval.accuracy import action_accuracy
from crilx.eval.ceiling import expert_ceiling
from crilx.eval.success import RolloutJob, RolloutPool, WorkerSpec, eval_seeds, run_policy, save_gif
from crilx.stream import TaskStream
from crilx.train.progress import progress_bar
from crilx.trajectories import Trajectories


@dataclass(frozen=True)
class SuccessRow:
    """A row of S and the episodes behind it: per task (by index) each episode's end reason and length."""

    row: list[float | None]
    episodes: dict[str, dict[str, list]]


class Evaluator:
    """Evaluation may read every task (the protocol restricts training, not testing)."""

    def __init__(
        self,
        stream: TaskStream,
        task_names: list[str],
        device: torch.device,
        episodes: int = 0,
        final_episodes: int | None = None,
        eval_seed: int = 1000,
        make_env: Callable[[str], Any | None] | None = None,
        make_expert: Callable[[str], Any | None] | None = None,
        step_cap: Callable[[str], int] | None = None,
        gifs: bool = True,
        cache_dir: Path | None = None,
        workers: int = 1,
        worker_spec: WorkerSpec | None = None,
        progress: bool = False,
        log: Callable[[dict], None] | None = None,
        media: Callable[[str, Path], None] | None = None,
        stop_threshold: float | None = None,
    ) -> None:
        self.stream = stream
        self.stop_threshold = stop_threshold  # the policy's closed-loop stop rule (crilx.eval.success)
        self.task_names = task_names
        self.device = device
        self.episodes = episodes  # rollouts per learned task after an intermediate stage
        self.final_episodes = episodes if final_episodes is None else final_episodes  # after the last stage
        self.eval_seed = eval_seed
        self.make_env = make_env
        self.make_expert = make_expert
        self.step_cap = step_cap
        self.gifs = gifs
        self.cache_dir = cache_dir
        self.workers = workers
        self.worker_spec = worker_spec
        self._pool: RolloutPool | None = None
        self.progress = progress
        self.log = log or (lambda d: None)
        self.media = media or (lambda key, path: None)  # a rollout GIF to show beside the metrics
        self._heldout: dict[int, Trajectories] = {}
        self._envs: dict[int, Any] = {}
        self.expert_success: list[float | None] = [None] * len(task_names)

    # -- R ------------------------------------------------------------------
    def heldout(self, task: int) -> Trajectories:
        if task not in self._heldout:
            self._heldout[task] = self.stream.heldout(task, phase="eval")
        return self._heldout[task]

    def accuracy_row(self, policy: torch.nn.Module, learned: list[int], n: int) -> list[float | None]:
        row: list[float | None] = [None] * n
        for j in learned:
            row[j] = action_accuracy(policy, self.heldout(j), self.device)
        return row

    # -- S ------------------------------------------------------------------
    @property
    def has_simulator(self) -> bool:
        return max(self.episodes, self.final_episodes) > 0 and self.make_env is not None and self._env(0) is not None

    def _env(self, task: int) -> Any | None:
        if task not in self._envs:
            self._envs[task] = self.make_env(self.task_names[task]) if self.make_env else None
        return self._envs[task]

    def _job(self, task: int, episodes: int) -> RolloutJob:
        name = self.task_names[task]
        cap = self.step_cap(name) if self.step_cap else 100
        return RolloutJob(name, eval_seeds(self.eval_seed, name, episodes), cap, self.stop_threshold)

    def success_row(
        self, policy: torch.nn.Module, learned: list[int], n: int, run_dir: Path, stage: int, final: bool = False
    ) -> SuccessRow | None:
        """Closed-loop success of every learned task; `final` (after the last stage) uses `final_episodes`.

        The evaluation resets of a smaller count are the first ones of a larger count, so an intermediate
        row and the final row share their first episodes."""
        count = self.final_episodes if final else self.episodes
        if not self.has_simulator:
            return None
        row: list[float | None] = [None] * n
        if count == 0:  # rollouts on the other kind of stage only: an empty row keeps S's rows in line with stages
            return SuccessRow(row, {})
        detail: dict[str, dict[str, list]] = {}
        jobs = [self._job(j, count) for j in learned]
        results = self._rollouts(policy, learned, jobs)
        for j, job, episodes in zip(learned, jobs, results):
            row[j] = float(np.mean([e.success for e in episodes]))
            detail[str(j)] = {"end": [e.end for e in episodes], "length": [e.length for e in episodes]}
            if self.expert_success[j] is None and self.make_expert is not None:
                expert = self.make_expert(job.task)
                if expert is not None:
                    ceiling_job = self._job(j, max(self.episodes, self.final_episodes))  # the final resets
                    self.expert_success[j] = expert_ceiling(self._env(j), expert, ceiling_job, self.cache_dir)
            if self.gifs:
                path = save_gif(run_dir / "rollouts" / f"stage{stage + 1}_{job.task}.gif", episodes[0].frames)
                self.media(f"rollouts/{job.task}", path)
        return SuccessRow(row, detail)

    def _rollouts(self, policy: torch.nn.Module, learned: list[int], jobs: list[RolloutJob]) -> list[list[Any]]:
        """In worker processes when `workers` > 1 (episodes split over them), else here, task by task."""
        if self.workers > 1 and self.worker_spec is not None:
            if self._pool is None:
                self._pool = RolloutPool(self.worker_spec, self.workers)
            return self._pool.run(jobs, policy)
        return [run_policy(self._env(j), policy, self.device, job)
                for j, job in zip(progress_bar(learned, "rollouts", self.progress, unit="tasks"), jobs)]

    def state_dict(self) -> dict[str, Any]:
        return {"expert_success": list(self.expert_success)}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.expert_success = list(state["expert_success"])

    def close(self) -> None:
        if self._pool is not None:
            self._pool.close()
            self._pool = None
        for env in self._envs.values():
            if env is not None:
                env.close()
        self._envs.clear()
