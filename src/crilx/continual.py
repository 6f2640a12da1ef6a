"""The continual loop (Algorithm 1 of the paper), readable top to bottom and blind to which method runs.

For each stage: take the stage's real data from the stream, ask the strategy for
replay of earlier tasks, train the policy on the mix, let the strategy update its
models on the same mix, evaluate every learned task, checkpoint, drop the data.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import torch

from crilx.eval.evaluator import Evaluator
from crilx.loggers import RunLogger
from crilx.replay.base import ReplayStrategy, StageContext
from crilx.replay.fidelity import TaskProfile
from crilx.replay.fidelity import measure as fidelity_of
from crilx.stream import TaskStream
from crilx.train.fit_cache import FitCache
from crilx.train.policy_trainer import PolicyTrainer
from crilx.trajectories import Trajectories


@dataclass
class Stage:
    index: int
    tasks: list[int]  # trained in this stage
    learned: list[int]  # evaluated after it


def plan_stages(num_tasks: int, offline: bool) -> list[Stage]:
    """One stage per task, or a single stage over all tasks for an offline (joint) model."""
    if offline:
        every = list(range(num_tasks))
        return [Stage(0, every, every)]
    return [Stage(t, [t], list(range(t + 1))) for t in range(num_tasks)]


@dataclass
class RunState:
    """What results.json reports, grown stage by stage and saved in every checkpoint."""

    accuracy: list[list[float | None]] = field(default_factory=list)
    success: list[list[float | None]] | None = None
    curve: list[dict[str, Any]] = field(default_factory=list)
    task_boundaries: list[int] = field(default_factory=list)
    timings: dict[str, float] = field(default_factory=dict)
    stage_timings: list[dict[str, float]] = field(default_factory=list)
    replay_stats: list[dict[str, Any]] = field(default_factory=list)
    spent: list[dict[str, Any]] = field(default_factory=list)  # per stage: what every trainable part consumed
    rollouts: list[dict[str, Any]] = field(default_factory=list)  # per stage: every episode's end and length
    profiles: dict[int, TaskProfile] = field(default_factory=dict)  # per learned task: a few numbers of its data
    global_step: int = 0
    stages_done: int = 0

    def state_dict(self) -> dict[str, Any]:
        return asdict(self)

    def load_state_dict(self, state: dict[str, Any]) -> None:
        for k, v in state.items():
            setattr(self, k, v)
        self.profiles = {int(t): TaskProfile(**p) if isinstance(p, dict) else p for t, p in self.profiles.items()}


@dataclass
class Budget:
    """Policy updates per task, the same for every method at every stage.

    With `epochs`, a task gets ceil(epochs x its demonstration frames / batch) updates: the paper's unit (800 epochs
    at batch 1024), counted over the new task's real frames only, so that a method replaying more data does not
    get more updates. With `steps`, every task gets that many. An offline stage over k tasks gets the sum over
    its tasks, as many updates as a sequential method makes over the whole sequence.
    """

    steps: int | None
    epochs: float | None
    batch_size: int
    curve_every: int
    offline_mix: str = "balanced"  # a key of OFFLINE_MIXES

    def task_steps(self, frames: int) -> int:
        if self.epochs is None:
            return int(self.steps)
        return max(1, math.ceil(self.epochs * frames / self.batch_size))

    def stage_steps(self, stage: Stage, frames_per_task: Mapping[int, int]) -> int:
        return sum(self.task_steps(frames_per_task[j]) for j in stage.tasks)

    def task_shares(self, stage: Stage, frames_per_task: Mapping[int, int]) -> dict[int, float] | None:
        """Each task's share of the stage's batches; None: every task present equally (lambda_i = 1/t).

        Only an offline stage (several tasks at once) can differ: its rule is `offline_mix`.
        """
        if len(stage.tasks) < 2:
            return None
        return OFFLINE_MIXES[self.offline_mix]([self.task_steps(frames_per_task[j]) for j in stage.tasks],
                                               stage.tasks)


def balanced_mix(updates: list[int], tasks: list[int]) -> dict[int, float] | None:
    """The paper's offline model: every task a 1/t share of every batch, from the first update on."""
    return None


def sequential_mix(updates: list[int], tasks: list[int]) -> dict[int, float]:
    """Each task the share of samples it gets over a whole sequential run with balanced replay.

    A sequential method trains task k for U_k updates with the k tasks learned so far each 1/(k+1) of a batch, so
    task i is drawn sum_{k>=i} U_k/(k+1) times over the run; the offline stage keeps those totals and differs from
    the sequential run only in the order of its samples (interleaved, not staged). The balanced mix gives the first
    task of three a third of the samples where a sequential run gives it about three fifths.
    """
    drawn = [sum(updates[k] / (k + 1) for k in range(i, len(updates))) for i in range(len(updates))]
    total = sum(drawn)
    return {j: d / total for j, d in zip(tasks, drawn)}


OFFLINE_MIXES: dict[str, Callable[[list[int], list[int]], dict[int, float] | None]] = {
    "balanced": balanced_mix,
    "sequential": sequential_mix,
}


@dataclass
class LoopParts:
    task_names: list[str]
    stream: TaskStream
    trainer: PolicyTrainer
    strategy: ReplayStrategy
    evaluator: Evaluator
    logger: RunLogger
    budget: Budget
    device: torch.device
    seed: int
    run_dir: Path
    progress: bool = False
    fits: FitCache = field(default_factory=lambda: FitCache(None))


class _Clock:
    def __init__(self, timings: dict[str, float]) -> None:
        self.timings = timings

    def __call__(self, phase: str):
        clock = self

        class _T:
            def __enter__(self):
                self.t = time.perf_counter()

            def __exit__(self, *exc):
                clock.timings[phase] = clock.timings.get(phase, 0.0) + time.perf_counter() - self.t

        return _T()


def run_continual(parts: LoopParts, state: RunState, on_stage_done: Callable[[RunState], None]) -> RunState:
    n = len(parts.task_names)
    stages = plan_stages(n, parts.strategy.offline)
    for stage in stages[state.stages_done :]:
        stage_t: dict[str, float] = {}
        clock = _Clock(stage_t)
        parts.stream.begin_stage(stage.index, stage.tasks)
        with clock("data"):
            real = Trajectories.concat([parts.stream.training(j) for j in stage.tasks])
        ctx = StageContext(
            stage=stage.index,
            tasks=stage.tasks,
            task_names=parts.task_names,
            num_tasks=n,
            policy=parts.trainer.policy,
            device=parts.device,
            seed=parts.seed * 1000 + stage.index,
            diag_dir=parts.run_dir / "replay" / f"task{stage.index + 1}",
            new_episodes=real.num_episodes // len(stage.tasks),
            last=stage.index == len(stages) - 1,
            progress=parts.progress,
            log=lambda rec, s=stage.index: parts.logger.log({"stage": s, **rec}),
            heldout=lambda j: parts.stream.heldout(j, phase="diagnostics"),
            fits=parts.fits,
        )
        with clock("replay_generate"):
            replay = parts.strategy.before_task(ctx)
        parts.stream.record_replay(replay, parts.strategy.keeps_real_data)
        with clock("replay_fidelity"):
            fidelity = _fidelity(parts, state, replay, stage.tasks, ctx.seed)
        for png in sorted(ctx.diag_dir.glob("*.png")):
            parts.logger.image(f"replay/task{stage.index + 1}/{png.stem}", png)
        state.replay_stats.append({**_replay_stats(stage.index, real, replay), "fidelity": fidelity})
        for task, f in fidelity.items():
            parts.logger.log({"event": "replay_fidelity", "stage": stage.index,
                              "task": parts.task_names[int(task)], **{k: v for k, v in f.items() if v is not None}})
        for j in stage.tasks:
            state.profiles[j] = TaskProfile.of(real.of_task(j))
        mixed = Trajectories.concat([real, replay])
        replayed = _replay_counts(replay)
        del replay  # its frames now live in `mixed`, which the policy and then the strategy's models train on

        state.task_boundaries.append(state.global_step)
        frames_per_task = {j: int(real.lengths[real.task == j].sum()) for j in stage.tasks}
        steps = parts.budget.stage_steps(stage, frames_per_task)
        shares = parts.budget.task_shares(stage, frames_per_task)
        with clock("policy_train"):
            fit, reused = _fit_policy(parts, state, stage, mixed, steps, shares, stage_t)
        stage_t["policy_train"] -= stage_t.get("eval_curve", 0.0)  # the curve's evaluations are counted apart
        state.global_step += steps
        with clock("replay_update"):
            models = parts.strategy.after_task(ctx, real, mixed) or {}
        del mixed
        state.spent.append(_spent(stage, steps, parts.budget.batch_size, stage_t["policy_train"], real, replayed,
                                  models, parts.strategy.memory_bytes(), shares, reused))
        with clock("eval_accuracy"):
            row = parts.evaluator.accuracy_row(parts.trainer.policy, stage.learned, n)
        with clock("eval_success"):
            ev = parts.evaluator.success_row(parts.trainer.policy, stage.learned, n, parts.run_dir, stage.index,
                                             final=stage.index == len(stages) - 1)
        state.accuracy.append(row)
        srow = None
        if ev is not None:
            srow = ev.row
            state.success = (state.success or []) + [srow]
            state.rollouts.append({"stage": stage.index, "episodes": ev.episodes})
        for k, v in stage_t.items():
            state.timings[k] = state.timings.get(k, 0.0) + v
        state.stage_timings.append(stage_t)
        state.stages_done += 1
        parts.logger.log({"event": "stage_done", "stage": stage.index, "accuracy": row, "success": srow,
                          "policy_loss": fit["final_loss"], **{f"time_{k}": v for k, v in stage_t.items()}})
        on_stage_done(state)
        del real
    return state


def _label(parts: LoopParts, stage: Stage) -> str:
    names = [parts.task_names[j] for j in stage.tasks]
    return names[0] if len(names) == 1 else f"{len(names)} tasks"


def _fit_policy(parts: LoopParts, state: RunState, stage: Stage, mixed: Trajectories, steps: int,
                shares: dict[int, float] | None, timings: dict[str, float]) -> tuple[dict[str, Any], bool]:
    """The stage's policy fit with its forgetting-curve points, through the fit cache: on the first task every
    sequential method makes this same fit, and it is made once (`crilx.train.fit_cache`). What the fit reads
    besides the trainer is named in the cache key: the mix, the budget, where the curve's points go, and the
    held-out data the curve scores."""
    heldout = [parts.evaluator.heldout(j) for j in stage.learned]
    inputs = (mixed, steps, parts.budget.batch_size, shares, parts.budget.curve_every, state.global_step,
              stage.index, stage.learned, len(parts.task_names), heldout)
    before = len(state.curve)
    curve_point = _curve_recorder(parts, state, stage, steps, timings)

    def fit() -> tuple[dict[str, Any], list[dict[str, Any]]]:
        summary = parts.trainer.fit(mixed, steps, parts.budget.batch_size, on_step=curve_point,
                                    progress=parts.progress, desc=f"policy {_label(parts, stage)}",
                                    task_shares=shares)
        return summary, state.curve[before:]

    (summary, points), reused = parts.fits.once(parts.trainer, inputs, fit, f"policy {_label(parts, stage)}")
    if reused:
        for point in points:
            state.curve.append(point)
            parts.logger.log({"event": "curve", "step": point["step"], "curve_accuracy": point["accuracy"],
                              "loss": point["loss"]})
        parts.logger.log({"event": "fit_reused", "part": "policy", "stage": stage.index})
    return summary, reused


def _curve_recorder(parts: LoopParts, state: RunState, stage: Stage, steps: int,
                    timings: dict[str, float]) -> Callable[[int, float], None]:
    """Every `curve_every` steps, held-out accuracy on the learned tasks; its time goes to timings["eval_curve"]."""
    every, last = parts.budget.curve_every, steps - 1
    n = len(parts.task_names)

    def record(step: int, loss: float) -> None:
        if (step + 1) % every and step != last:
            return
        t0 = time.perf_counter()
        row = parts.evaluator.accuracy_row(parts.trainer.policy, stage.learned, n)
        timings["eval_curve"] = timings.get("eval_curve", 0.0) + time.perf_counter() - t0
        learned = [row[j] for j in stage.learned]
        point = {"step": state.global_step + step + 1, "task": stage.index, "accuracy": sum(learned) / len(learned),
                 "per_task": row, "loss": loss}
        state.curve.append(point)
        parts.logger.log({"event": "curve", "step": point["step"], "curve_accuracy": point["accuracy"], "loss": loss})

    return record


def _fidelity(parts: LoopParts, state: RunState, replay: Trajectories, current: list[int], seed: int) -> dict[str, dict]:
    """Replay fidelity per earlier task against its held-out frames (read for diagnostics only); the stage's
    own tasks compete in the identifiability classifier, so it is not trivially 1 with one earlier task."""
    if replay.num_episodes == 0 or not replay.replayed:
        return {}
    learned = sorted(set(state.profiles) | set(current))
    heldout = {j: parts.stream.heldout(j, phase="diagnostics") for j in learned}
    return fidelity_of(replay, heldout, state.profiles, seed=seed)


def _replay_stats(stage: int, real: Trajectories, replay: Trajectories) -> dict[str, Any]:
    """Action histograms of real and replayed data: a cheap measure of replay quality."""
    def hist(t: Trajectories) -> list[int]:
        return np.bincount(t.actions, minlength=7).tolist() if t.num_frames else [0] * 7

    return {"stage": stage, "real_actions": hist(real), "replay_actions": hist(replay),
            "replay_episodes": replay.num_episodes, "replay_frames": replay.num_frames,
            "replay_mean_len": float(replay.lengths.mean()) if replay.num_episodes else None}


def _replay_counts(replay: Trajectories) -> dict[str, dict[str, int]]:
    """Frames and episodes replayed per task: all that the stage's ledger keeps of the replay once it is mixed."""
    tasks = np.unique(replay.task)
    return {"frames": {str(int(t)): int(np.sum(replay.lengths[replay.task == t])) for t in tasks},
            "episodes": {str(int(t)): int(np.sum(replay.task == t)) for t in tasks}}


def _spent(stage: Stage, steps: int, batch: int, policy_seconds: float, real: Trajectories,
           replayed: dict[str, dict[str, int]], models: dict[str, dict[str, Any]], memory_bytes: int,
           shares: dict[int, float] | None = None, policy_reused: bool = False) -> dict[str, Any]:
    """What this stage consumed, so parity between methods can be read off results.json."""
    per_task, eps = replayed["frames"], replayed["episodes"]
    present = sorted(set(stage.tasks) | {int(t) for t in per_task})
    shares = shares or {j: 1 / len(present) for j in present}
    return {"stage": stage.index, "policy_updates": steps, "policy_samples": steps * batch,
            "policy_task_shares": {str(j): round(float(w), 6) for j, w in shares.items()},
            "policy_epochs": steps * batch / max(1, real.num_frames),  # passes over the stage's real frames
            "policy_seconds": float(policy_seconds), "policy_reused": bool(policy_reused),
            "replay_frames_per_task": per_task,
            "replay_episodes_per_task": eps, "models": models, "memory_bytes": int(memory_bytes)}
