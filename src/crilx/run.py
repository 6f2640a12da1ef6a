"""One run from a resolved config: build the parts, resume if a checkpoint exists, loop, write results.json."""

from __future__ import annotations

import hashlib
import json
import logging
import platform
import random
import resource
import sys
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch
from omegaconf import DictConfig, OmegaConf

from crilx import machine
from crilx.config import tasks_of
from crilx.continual import Budget, LoopParts, RunState, run_continual
from crilx.data.split import split_episodes
from crilx.eval.evaluator import Evaluator
from crilx.eval.success import WorkerSpec
from crilx.io import atomic_write_json
from crilx.loggers import build_logger
from crilx.models.dcgan import num_bytes
from crilx.models.policy import POLICIES
from crilx.replay import REPLAYS, build_replay
from crilx.runlock import holding
from crilx.sources import source_of
from crilx.stream import TaskStream
from crilx.train.augment import AugmentConfig
from crilx.train.fit_cache import FitCache
from crilx.train.policy_trainer import PolicyTrainer
from crilx.validate import validate
from crilx.workspace import GlobalRng, RunClock, Value, Workspace, peek

log = logging.getLogger(__name__)


class RunConflictError(RuntimeError):
    """The run directory holds a run made with a different config."""


def resolve_device(name: str) -> torch.device:
    if name == "auto":
        return torch.device("cuda" if torch.cuda.is_available() else "cpu")
    return torch.device(name)


def seed_everything(seed: int) -> None:
    random.seed(seed)
    np.random.seed(seed % 2**32)
    torch.manual_seed(seed)


# Settings added after runs were recorded, at the value that does what the code did before they existed: left out
# of the digest at that value, so a sweep started under older code resumes under newer code. A setting belongs here
# only if its value here means "as before" for good; a new setting that changes nothing by default is added here.
NEUTRAL_SETTINGS: dict[str, Any] = {
    "predictor.motion_weight": 0.0,
    "predictor.gdl_weight": 0.0,
    "predictor.from_first": False,
    "train.offline_mix": "balanced",
    "train.lr_schedule": "constant",
    "data.env.object_marker": False,
    "data.env.grip": "open",
    "replay.episode_factor": 1,
    "replay.soft_labels": False,
    "replay.labeller": "previous",
    "budget.soft_labels": False,
    "budget.predictor_skips": False,
    "predictor.skips": False,
    "predictor.weight_average": 0.0,
    "predictor.net_move": False,
    "predictor.anchor_mask_weight": 0.0,
    "budget.imagine_leg_cap": False,
    "replay.leg_cap": False,
    "replay.predictor_data": "mixed",
    "replay.predictor_depth": 20,
    "replay.predictor_weights": "previous",
    "budget.predictor_weights": "previous",
}

# Settings that only an offline strategy (one stage over several tasks) reads: left out of every other run's digest
# (a continual run, or an offline run of one task: crilx-ceiling's), so a preset can set them without changing the
# identity of the runs it already recorded.
OFFLINE_SETTINGS: tuple[str, ...] = ("train.offline_mix",)


def _drop(c: dict[str, Any], key: str) -> None:
    *path, name = key.split(".")
    node: Any = c
    for part in path:
        node = node.get(part) if isinstance(node, dict) else None
    if isinstance(node, dict):
        node.pop(name, None)


def config_digest(cfg: DictConfig) -> str:
    """Hash of what determines the results (not where they go, where the data is cached or how they are shown),
    so a finished run is recognised on another machine whose demonstration store lives elsewhere."""
    c = OmegaConf.to_container(cfg, resolve=True)
    for k in ("out_root", "progress", "logger", "sweep", "fit_cache"):
        c.pop(k, None)  # type: ignore[union-attr]
    for key, value in NEUTRAL_SETTINGS.items():
        found = OmegaConf.select(cfg, key, default=None)
        if found == value and type(found) is type(value):
            _drop(c, key)  # type: ignore[arg-type]
    if not REPLAYS.get(cfg.replay.name).offline or len(tasks_of(cfg)) < 2:
        for key in OFFLINE_SETTINGS:
            _drop(c, key)  # type: ignore[arg-type]
    c.get("data", {}).pop("workers", None)  # type: ignore[union-attr]
    c.get("data", {}).pop("root", None)  # type: ignore[union-attr]  # the store's cache key holds what matters
    c.get("eval", {}).pop("workers", None)  # type: ignore[union-attr]
    return hashlib.sha256(json.dumps(c, sort_keys=True).encode()).hexdigest()[:16]


def versions() -> dict[str, str]:
    import importlib.metadata as md

    out = {"python": platform.python_version()}
    for pkg in ("crilx", "torch", "numpy", "metaworld", "mujoco", "gymnasium", "hydra-core", "wandb"):
        try:
            out[pkg] = md.version(pkg)
        except md.PackageNotFoundError:
            pass
    return out


@dataclass
class RunParts:
    """Everything one run is built from; `workspace` names the parts whose state a checkpoint holds."""

    tasks: list[str]
    stream: TaskStream
    trainer: PolicyTrainer
    strategy: Any
    evaluator: Evaluator
    logger: Any
    state: RunState
    workspace: Workspace
    data_seconds: float
    clock: RunClock
    device: torch.device
    experts: dict[str, str]  # each task's expert version (expert_versions), read once a run


def train(cfg: DictConfig, run_dir: Path) -> dict[str, Any]:
    """Run (or resume, or skip if finished) the continual experiment that `cfg` describes, in `run_dir`."""
    validate(cfg)
    run_dir = Path(run_dir)
    with holding(run_dir):
        return _train(cfg, run_dir)


def _train(cfg: DictConfig, run_dir: Path) -> dict[str, Any]:
    results_path = run_dir / "results.json"
    digest = config_digest(cfg)
    experts = expert_versions(cfg)
    done = _finished(results_path, digest, run_dir, experts)
    if done is not None:
        return done

    parts = build_parts(cfg, run_dir, digest, experts)
    loop = LoopParts(parts.tasks, parts.stream, parts.trainer, parts.strategy, parts.evaluator, parts.logger,
                     Budget(cfg.train.steps, cfg.train.epochs, cfg.train.batch_size, cfg.train.curve_every,
                            cfg.train.offline_mix),
                     parts.device, cfg.seed, run_dir, progress=cfg.progress, fits=FitCache(cfg.get("fit_cache")))

    def on_stage_done(st: RunState) -> None:
        parts.workspace.save(run_dir / "checkpoints", st.stages_done)
        atomic_write_json(results_path, results_of(cfg, parts, digest, "partial"))

    try:
        run_continual(loop, parts.state, on_stage_done)
        out = results_of(cfg, parts, digest, "complete")
        _check_finite(out)
        atomic_write_json(results_path, out)
        parts.logger.summary({"final_accuracy": _mean_last(parts.state.accuracy),
                              "final_success": _mean_last(parts.state.success)})
        return out
    finally:
        parts.evaluator.close()
        parts.logger.finish()


def expert_versions(cfg: DictConfig) -> dict[str, str]:
    """Each task's expert version: what the demonstrations were made by. Not in the config digest (the digests
    recorded before it would all change), so a finished run's record is checked against it apart."""
    source = source_of(cfg)
    out = {}
    for task in tasks_of(cfg):
        expert = source.make_expert(str(task))
        out[str(task)] = str(getattr(expert, "version", "")) if expert is not None else ""
    return out


def _finished(results_path: Path, digest: str, run_dir: Path, experts: dict[str, str]) -> dict[str, Any] | None:
    """A finished run's results (the run is skipped), None to go on; another config's run, or one whose
    demonstrations came from other expert versions (where its record names them), is refused."""
    if not results_path.exists():
        return None
    done = json.loads(results_path.read_text())
    if done.get("config_digest") != digest:
        raise RunConflictError(f"{run_dir} holds a run with another config; pick another sweep=NAME or out_root=DIR")
    changed = sorted(t for t, v in (done.get("experts") or {}).items() if experts.get(t, v) != v)
    if changed:
        was = ", ".join(f"{t} {done['experts'][t]} -> {experts[t]}" for t in changed)
        raise RunConflictError(f"{run_dir} holds a run on demonstrations of other expert versions ({was}); pick "
                               "another sweep=NAME or out_root=DIR")
    if done.get("status") == "complete":
        log.info("already finished: %s", results_path)
        return done
    return None


def build_parts(cfg: DictConfig, run_dir: Path, digest: str, experts: dict[str, str]) -> RunParts:
    """Build every part from the config, then restore them from the newest checkpoint if there is one."""
    clock = RunClock()
    if cfg.threads:
        torch.set_num_threads(cfg.threads)
    device = resolve_device(cfg.device)
    seed_everything(cfg.seed)
    tasks = tasks_of(cfg)
    source = source_of(cfg)

    t0 = time.perf_counter()
    demos = source.demonstrations(cfg, tasks)
    splits = [split_episodes(d.num_episodes, cfg.data.heldout_episodes, cfg.data.split_seed) for d in demos]
    stream = TaskStream(demos, splits)
    data_seconds = time.perf_counter() - t0

    policy_name, policy_kwargs, augment_cfg = policy_spec(cfg)
    policy = POLICIES.build(policy_name, **policy_kwargs)
    trainer = PolicyTrainer(policy, cfg.train.lr, augment_cfg, device, seed=cfg.seed,
                            channels_last=cfg.train.channels_last, bf16=cfg.train.bf16,
                            weight_average=cfg.train.weight_average,
                            lr_schedule=cfg.train.get("lr_schedule", "constant"))  # absent from older runs' configs
    strategy = build_replay(cfg, len(tasks), device, seed=cfg.seed + 1)

    ckpt_dir = run_dir / "checkpoints"
    saved = peek(ckpt_dir)
    if saved is not None and saved.get("config_digest") != digest:
        raise RunConflictError(f"{ckpt_dir} holds checkpoints of another config; pick another sweep=NAME")
    resume_id = saved["parts"]["logger"]["value"] if saved is not None and "parts" in saved else None
    logger = build_logger(cfg, run_dir, resume_id=resume_id)
    evaluator = Evaluator(
        stream, tasks, device, episodes=cfg.eval.episodes, final_episodes=cfg.eval.final_episodes,
        eval_seed=cfg.eval.seed,
        make_env=lambda t: source.make_env(cfg, t), make_expert=source.make_expert, step_cap=source.step_cap,
        gifs=cfg.eval.gifs, cache_dir=Path(cfg.data.root), workers=cfg.eval.workers,
        stop_threshold=cfg.eval.stop_threshold,
        worker_spec=WorkerSpec(policy_name, policy_kwargs,
                               cfg.task_sequence.name, OmegaConf.to_container(cfg, resolve=True)),
        progress=cfg.progress, log=logger.log, media=logger.video,
    )
    state = RunState()
    workspace = Workspace(digest, {
        "state": state, "trainer": trainer, "strategy": strategy, "stream": stream, "evaluator": evaluator,
        "clock": clock, "logger": Value(lambda: getattr(getattr(logger, "run", None), "id", None)),
        "rng": GlobalRng(),  # last: restoring the others must not draw from the restored RNGs
    })
    if saved is not None:
        workspace.load_state_dict(saved)
        log.info("resuming %s after stage %d", run_dir, state.stages_done)
    else:
        logger.log({"event": "start", "method": cfg.method.name, "seed": cfg.seed, "tasks": tasks})
    return RunParts(tasks, stream, trainer, strategy, evaluator, logger, state, workspace, data_seconds, clock, device,
                    experts)


def policy_spec(cfg: DictConfig) -> tuple[str, dict[str, Any], AugmentConfig]:
    """The policy's registry name, its constructor arguments and its augmentation, from `cfg.policy`."""
    policy_cfg = OmegaConf.to_container(cfg.policy, resolve=True)
    augment = policy_cfg.pop("augment", None) or {}  # type: ignore[union-attr]
    kwargs = {"frame_size": cfg.data.env.frame_size, **{k: v for k, v in policy_cfg.items() if k != "name"}}
    augment_cfg = AugmentConfig(**{k: tuple(v) if isinstance(v, list) else v for k, v in augment.items()})
    return cfg.policy.name, kwargs, augment_cfg


def results_of(cfg: DictConfig, parts: RunParts, digest: str, status: str) -> dict[str, Any]:
    """results.json: every figure measured so far, what was spent, and how to reproduce it."""
    st, kept, elapsed = parts.state, parts.strategy.memory_bytes(), parts.clock.seconds()
    return {
        "method": cfg.method.name, "seed": cfg.seed, "sweep": cfg.sweep, "preset": cfg.preset.name,
        "tasks": parts.tasks, "offline": bool(parts.strategy.offline), "status": status,
        "accuracy": st.accuracy, "success": st.success, "expert_success": parts.evaluator.expert_success,
        "curve": st.curve, "task_boundaries": st.task_boundaries, "replay_stats": st.replay_stats,
        "demonstrations": {str(j): asdict(p) for j, p in sorted(st.profiles.items())},
        "spent": _spent_totals(st.spent, elapsed), "rollouts": st.rollouts,
        "timings": {**st.timings, "data_load": parts.data_seconds, "total": elapsed, "stages": st.stage_timings},
        "memory_bytes": kept,
        "memory": {"replay_bytes": kept, "policy_bytes": num_bytes(parts.trainer.policy)},
        "data_access": parts.stream.ledger_dicts(), "device": str(parts.device), "machine": machine.describe(),
        "peak_rss_bytes": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024,
        "config_digest": digest, "config": OmegaConf.to_container(cfg, resolve=True), "versions": versions(),
        "experts": parts.experts,
        "command": " ".join(sys.argv),
    }


def _spent_totals(stages: list[dict[str, Any]], seconds: float) -> dict[str, Any]:
    """Totals over the stages of what every trainable part consumed, beside the per-stage records."""
    models: dict[str, dict[str, float]] = {}
    for name in dict.fromkeys(n for st in stages for n in st["models"]):  # first-seen order
        used = [st["models"][name] for st in stages if name in st["models"]]
        # a figure only some stages record (a run resumed across a version that added it) has no honest total
        models[name] = {k: sum(u[k] for u in used) for k in used[0] if all(k in u for u in used)}
    frames: dict[str, list[int]] = {}
    for st in stages:
        for t, f in st["replay_frames_per_task"].items():
            frames.setdefault(t, []).append(f)
    return {
        "policy_updates": sum(st["policy_updates"] for st in stages),
        "policy_samples": sum(st["policy_samples"] for st in stages),
        "models": models,
        "replay_frames": sum(sum(st["replay_frames_per_task"].values()) for st in stages),
        "replay_frames_per_task_mean": (float(np.mean([f for fs in frames.values() for f in fs]))
                                        if frames else 0.0),
        "wall_seconds": seconds,
        "stages": stages,
    }


def _mean_last(m: list[list[float | None]] | None) -> float | None:
    if not m:
        return None
    vals = [v for v in m[-1] if v is not None]
    return float(np.mean(vals)) if vals else None


def _check_finite(out: dict[str, Any]) -> None:
    """Never write NaN metrics as if they were results."""
    for key in ("accuracy", "success"):
        for row in out.get(key) or []:
            for v in row:
                if v is not None and not np.isfinite(v):
                    raise FloatingPointError(f"non-finite {key} in results; refusing to write them")
