"""What the predictor probes share: one task's quick-preset demonstrations split as a run splits them, an open-loop
rollout of a held-out episode under its real moves, the red arm read from frames, and a saved run restored at one
stage's checkpoint, so that every probe measures
the arm and rolls out the same way."""
import shutil
import tempfile
from pathlib import Path

import numpy as np
import torch
from omegaconf import OmegaConf

from crilx.config import compose_config
from crilx.data.store import DemoStore
from crilx.frames import float_to_uint8, to_tensor
from crilx.models.registry import PREDICTOR
from crilx.replay.generative import build_part
from crilx.run import build_parts, expert_versions
from crilx.sim.actions import MOVES, NUM_ACTIONS, STOP
from crilx.sources import spec_for_task

YS, XS = np.mgrid[:64, :64]


def quick_split(task: str, n_train: int = 20, n_held: int = 5):
    """The task's demonstrations under the quick preset's spec: (training Demos, [held-out (frames, actions)])."""
    cfg = compose_config(["preset=quick"])
    demos = DemoStore(cfg.data.root).load(spec_for_task(task, cfg))
    return demos.select(np.arange(n_train)), [demos.episode(i) for i in range(n_train, n_train + n_held)]


def arm_mask(frames: np.ndarray) -> np.ndarray:
    """(T, 64, 64, 3) uint8 -> (T, 64, 64) bool: the pixels of the red arm."""
    f = frames.astype(np.int16)
    return (f[..., 0] > 120) & (f[..., 1] < 70) & (f[..., 2] < 70)


def arm(frames: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(T, 64, 64, 3) uint8 -> red-arm centroid (T, 2) in pixels and arm-red pixel count (T,)."""
    m = arm_mask(frames)
    n = m.sum((1, 2))
    c = np.stack([(YS * m).sum((1, 2)), (XS * m).sum((1, 2))], 1) / np.maximum(n, 1)[:, None]
    return c, n


def open_loop(predictor, frames: np.ndarray, actions: np.ndarray, moves: int, task: int = 0) -> np.ndarray:
    """Frames (T, 64, 64, 3) uint8 and their actions -> the predictor's frames from frames[0] under the real moves,
    (min(T, moves + 1), 64, 64, 3) uint8, each prediction fed back, the predictor told the run's task index `task`;
    the first frame and the net move are passed to every step (an anchored or from_first predictor reads them, the
    others ignore them)."""
    T = min(len(frames), moves + 1)
    first = to_tensor(frames[:1], "cpu")
    x, out = first, [frames[0]]
    task_ids = torch.full((1,), task, dtype=torch.long)
    moved = torch.zeros(1, 3)
    with torch.inference_mode():
        for t in range(T - 1):
            moved = moved + torch.as_tensor(MOVES[actions[t : t + 1]], dtype=torch.float32)
            x = predictor.step(x, torch.as_tensor(actions[t : t + 1]), task_ids, first, moved)
            out.append(float_to_uint8(x)[0].numpy())
    return np.stack(out)


def restore(run: Path, stage: int, data_env: dict | None = None):
    """A saved run's parts as they were right after `stage` (its config, its checkpoint of that stage only, copied
    aside so the run is left alone): (config, RunParts). `data_env`: settings of `data.env` to read the run's
    demonstrations under instead (e.g. `forward_at_reset=False`, the first frames a run made before it recorded)."""
    cfg = OmegaConf.load((sorted((run / ".hydra").glob("*/config.yaml")) or [run / ".hydra" / "config.yaml"])[-1])
    if data_env:
        cfg = OmegaConf.merge(cfg, {"data": {"env": data_env}})
    with tempfile.TemporaryDirectory() as tmp:
        (Path(tmp) / "checkpoints").mkdir()
        for p in (run / "checkpoints").glob(f"stage{stage}.*"):
            shutil.copy(p, Path(tmp) / "checkpoints" / p.name)
        saved = torch.load(Path(tmp) / "checkpoints" / f"stage{stage}.pt", weights_only=False, map_location="cpu")
        return cfg, build_parts(cfg, Path(tmp), saved["config_digest"], expert_versions(cfg))


def refit(cfg, parts, settings: list[str]):
    """A predictor built from the run's predictor config with `settings` (KEY=VALUE) changed and trained as stage 0
    trains it (reach's training split, the run's predictor steps, batch and seed), so that predictor settings
    compare under the same policy: (predictor, label)."""
    parts.stream.begin_stage(0, [0])
    pcfg = OmegaConf.merge(cfg, OmegaConf.from_dotlist([f"predictor.{kv}" for kv in settings]))
    predictor, budget = build_part(pcfg, PREDICTOR, len(parts.tasks), "cpu", cfg.seed + 7, num_actions=NUM_ACTIONS)
    predictor.fit(parts.stream.training(0), budget.steps, budget.batch_size)
    return predictor, f"refit ({', '.join(settings) or 'the same config'})"


def plan_succeeds(env, seed: int, actions: np.ndarray) -> bool:
    """Execute a move sequence open loop from the reset `seed` (up to its first stop): does Meta-World flag success?"""
    env.reset(seed)
    for a in actions:
        if int(a) == STOP:
            break
        if env.step(int(a))[1]:
            return True
    return False
