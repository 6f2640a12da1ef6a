"""Pictures of what a strategy replays, saved with every stage so a person can judge replay quality."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

from crilx.io import atomic_write_bytes, atomic_write_json
from crilx.sim.actions import NAMES

SCALE = 2


def _png(path: Path, img: np.ndarray) -> Path:
    buf = io.BytesIO()
    Image.fromarray(img).save(buf, format="PNG")
    return atomic_write_bytes(path, buf.getvalue())


def _up(frames: np.ndarray) -> np.ndarray:
    return np.repeat(np.repeat(frames, SCALE, axis=-3), SCALE, axis=-2)


def first_frame_grid(path: Path, frames_per_task: dict[str, np.ndarray], per_row: int = 8) -> Path:
    """One row per task of up to `per_row` generated first frames, the task name above it."""
    s = 64 * SCALE
    label = 14
    rows = []
    for name, frames in frames_per_task.items():
        tiles = _up(np.asarray(frames[:per_row]))
        row = np.full((label + s, per_row * s, 3), 255, np.uint8)
        for i, t in enumerate(tiles):
            row[label:, i * s : (i + 1) * s] = t
        img = Image.fromarray(row)
        ImageDraw.Draw(img).text((2, 1), name, fill=(0, 0, 0))
        rows.append(np.asarray(img))
    return _png(path, np.concatenate(rows, axis=0))


def trajectory_strips(path: Path, episodes: list[tuple[str, np.ndarray, np.ndarray]], width: int = 10) -> Path:
    """Each generated trajectory as a strip of `width` frames evenly over time, labelled with the actions taken."""
    s = 64 * SCALE
    label = 14
    rows = []
    for name, frames, actions in episodes:
        idx = np.unique(np.linspace(0, len(frames) - 1, min(width, len(frames))).round().astype(int))
        row = np.full((label + s + 12, width * s, 3), 255, np.uint8)
        for i, k in enumerate(idx):
            row[label : label + s, i * s : (i + 1) * s] = _up(frames[k])
        img = Image.fromarray(row)
        d = ImageDraw.Draw(img)
        d.text((2, 1), f"{name}  ({len(frames)} frames)", fill=(0, 0, 0))
        for i, k in enumerate(idx):
            d.text((i * s + 2, label + s), f"t={k} {NAMES[int(actions[k])]}", fill=(0, 0, 0))
        rows.append(np.asarray(img))
    return _png(path, np.concatenate(rows, axis=0))


def save_replay_diagnostics(diag_dir: Path, replay, task_names: list[str], per_task: int = 8, strips: int = 2) -> None:
    """first_frames.png, trajectories.png and one GIF per earlier task, for the replay handed to a stage."""
    from crilx.eval.success import save_gif

    if replay.num_episodes == 0:
        return
    firsts, episodes = {}, []
    for task in np.unique(replay.task):
        ids = np.flatnonzero(replay.task == task)
        name = task_names[int(task)]
        firsts[name] = replay.first_frames()[ids[:per_task]]
        for i in ids[:strips]:
            f, a = replay.episode(int(i))
            episodes.append((name, f, a))
        f, _ = replay.episode(int(ids[0]))
        if len(f) > 1:
            save_gif(diag_dir / f"trajectory_{name}.gif", f)
    first_frame_grid(diag_dir / "first_frames.png", firsts)
    if any(len(f) > 1 for _, f, _ in episodes):
        trajectory_strips(diag_dir / "trajectories.png", episodes)


def save_json(diag_dir: Path, name: str, obj: dict) -> Path:
    return atomic_write_json(diag_dir / name, obj)
