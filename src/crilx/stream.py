"""The task stream: the data layer that enforces the continual protocol and records every access.

While stage t trains, only the tasks of that stage may be read for training
(task t in a continual run; every task in an offline run, which only a strategy
that keeps real data may ask for). Held-out episodes go to evaluation and
diagnostics only. Every hand-out is written to the ledger that results.json
carries, so a run can prove afterwards what it read.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from crilx.trajectories import Trajectories


class ProtocolViolation(RuntimeError):
    """Training asked for real data the continual protocol does not allow at this stage."""


@dataclass(frozen=True)
class Access:
    stage: int
    task: int
    split: str  # "train" | "heldout" | "replay"
    phase: str  # "train" | "eval" | "diagnostics" | "replay"
    episodes: int
    frames: int
    real: bool = True


class TaskStream:
    """Per task, a fixed split of its demonstrations into training and held-out episodes."""

    def __init__(self, demos: list[Trajectories], splits: list[tuple[np.ndarray, np.ndarray]]) -> None:
        self._demos = demos
        self._splits = splits
        self._stage = -1
        self._allowed: frozenset[int] = frozenset()
        self.ledger: list[Access] = []

    @property
    def num_tasks(self) -> int:
        return len(self._demos)

    def begin_stage(self, stage: int, tasks: list[int]) -> None:
        self._stage = stage
        self._allowed = frozenset(tasks)

    def training(self, task: int) -> Trajectories:
        """Task `task`'s training episodes; only for a task of the current stage."""
        if task not in self._allowed:
            raise ProtocolViolation(
                f"stage {self._stage} may read training data of tasks {sorted(self._allowed)} only, not task {task}"
            )
        return self._hand_out(task, 0, "train", "train")

    def heldout(self, task: int, phase: str = "eval") -> Trajectories:
        """Held-out episodes: never trained on; for evaluation and diagnostics."""
        if phase == "train":
            raise ProtocolViolation("held-out episodes are never handed out for training")
        return self._hand_out(task, 1, "heldout", phase)

    def record_replay(self, replay: Trajectories, keeps_real_data: bool) -> None:
        """Log what a strategy replays; real (non-generated) replay is only allowed if it declared keeping it."""
        if replay.num_episodes and not replay.replayed and not keeps_real_data:
            raise ProtocolViolation(
                "a strategy that does not declare keeps_real_data returned real demonstrations as replay"
            )
        for task in np.unique(replay.task):
            sub = replay.task == task
            frames = int(replay.lengths[sub].sum())
            self.ledger.append(
                Access(self._stage, int(task), "replay", "replay", int(sub.sum()), frames, real=not replay.replayed)
            )

    def _hand_out(self, task: int, which: int, split: str, phase: str) -> Trajectories:
        ids = self._splits[task][which]
        out = self._demos[task].select(ids)
        out = out.with_task(task)
        self.ledger.append(Access(self._stage, task, split, phase, out.num_episodes, out.num_frames))
        return out

    def lengths(self, task: int) -> np.ndarray:
        """Episode lengths of a task's training split (metadata the strategy of that stage may use)."""
        return self._demos[task].lengths[self._splits[task][0]]

    def ledger_dicts(self) -> list[dict]:
        return [asdict(a) for a in self.ledger]

    def state_dict(self) -> dict:
        """The ledger is the stream's state: a resumed run keeps every access made before it stopped."""
        return {"ledger": self.ledger_dicts()}

    def load_state_dict(self, state: dict) -> None:
        self.ledger = [Access(**a) for a in state["ledger"]]
