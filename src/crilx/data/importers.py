"""Bring-your-own demonstrations: validate a source completely, then write it to the store in one step.

Two layouts are read:

- the paper's public-code folder: `SRC/rollout0/`, `SRC/rollout1/`, ... (sorted by number), each
  with frames `0.png, 1.png, ...` and `actions.npy` of (T, 4) or (T, 3) moves (all zeros = stop),
  mapped to the 7 discrete actions with `from_move`;
- a plain `.npz` with `frames` (T, 64, 64, 3) uint8, `actions` (T,) ints in [0, 7) and
  `episode_ends` (E,) strictly increasing cumulative ends.

Frames must already be 64x64 RGB (an alpha channel is dropped). They are not resized here:
a resampling filter would change the pixels the policy sees, so that choice is left to the
user, who can make it once and check the result with `crilx-data show`.
"""

from __future__ import annotations

import hashlib
import re
import zipfile
from pathlib import Path

import numpy as np

from crilx.data.store import DemoSpec, DemoStore, check_task_name
from crilx.sim.actions import NUM_ACTIONS, from_move
from crilx.sim.env import EnvSettings
from crilx.sim.rollout import Episode
from crilx.trajectories import FRAME_SHAPE

_ROLLOUT = re.compile(r"^rollout(\d+)$")
_FRAME = re.compile(r"^(\d+)\.png$")
UNKNOWN_SEED = -1  # imported episodes have no Meta-World reset seed


class DemoImportError(Exception):
    """A source that cannot be imported; the one-line message names the offending file."""


def import_source(src: str | Path, task: str, store: DemoStore) -> DemoSpec:
    """Import `src` as the demonstrations of `task`, replacing any earlier import of that task."""
    src = Path(src)
    try:
        check_task_name(task)
    except ValueError as e:
        raise DemoImportError(str(e)) from None
    if src.is_dir():
        episodes = read_rollout_folder(src)
    elif src.is_file() and src.suffix == ".npz":
        episodes = read_npz(src)
    elif not src.exists():
        raise DemoImportError(f"{src}: no such file or folder")
    else:
        raise DemoImportError(f"{src}: expected a folder of rolloutK/ folders or a .npz file")
    spec = DemoSpec(
        task=task,
        episodes=len(episodes),
        seed=0,
        env=EnvSettings(),
        expert_version=f"import-{_digest(episodes)}",
        source="imported",
    )
    with store.lock(spec):
        store.write(spec, episodes, attempted=None, extra={"imported_from": str(src.resolve())})
    for old in store.imported_specs(task):
        if old.key() != spec.key():
            with store.lock(old):
                store.remove(old)
    return spec


def _digest(episodes: list[Episode]) -> str:
    h = hashlib.sha256()
    for e in episodes:
        h.update(np.ascontiguousarray(e.frames).data)
        h.update(np.ascontiguousarray(e.actions, np.int64).data)
        h.update(str(e.length).encode())
    return h.hexdigest()[:16]


# -- the paper's folder layout ----------------------------------------------------------------


def read_rollout_folder(src: Path) -> list[Episode]:
    rollouts: dict[int, Path] = {}
    for d in src.iterdir():
        m = _ROLLOUT.match(d.name)
        if m and d.is_dir():
            k = int(m.group(1))
            if k in rollouts:
                raise DemoImportError(f"{d}: rollout number {k} appears twice (also {rollouts[k].name})")
            rollouts[k] = d
    if not rollouts:
        raise DemoImportError(f"{src}: no rolloutK/ folders (rollout0/, rollout1/, ...) found")
    return [_read_rollout(rollouts[k]) for k in sorted(rollouts)]


def _read_rollout(d: Path) -> Episode:
    act_file = d / "actions.npy"
    if not act_file.is_file():
        raise DemoImportError(f"{act_file}: missing; each rollout folder needs actions.npy of 4-d moves")
    try:
        moves = np.load(act_file, allow_pickle=False)
    except (OSError, ValueError) as e:
        raise DemoImportError(f"{act_file}: not a readable .npy file ({e})") from None
    if moves.ndim != 2 or moves.shape[1] not in (3, 4) or not np.issubdtype(moves.dtype, np.number):
        raise DemoImportError(f"{act_file}: expected (T, 4) moves, got {moves.dtype} {moves.shape}")
    pngs = {int(m.group(1)): f for f in d.iterdir() if (m := _FRAME.match(f.name))}
    if not pngs:
        raise DemoImportError(f"{d}: no frames (0.png, 1.png, ...)")
    for i in range(len(pngs)):
        if i not in pngs:
            raise DemoImportError(f"{d / f'{i}.png'}: missing; frames must be numbered 0..{len(pngs) - 1}")
    if len(moves) != len(pngs):
        raise DemoImportError(f"{act_file}: {len(moves)} actions for {len(pngs)} frames; they must match")
    frames = np.stack([_read_png(pngs[i]) for i in range(len(pngs))])
    actions = np.asarray([from_move(m) for m in moves], np.int64)
    return Episode(frames, actions, True, UNKNOWN_SEED)


def _read_png(f: Path) -> np.ndarray:
    from PIL import Image, UnidentifiedImageError

    try:
        with Image.open(f) as im:
            im.load()
            size, mode = im.size, im.mode
            if size != FRAME_SHAPE[:2][::-1]:
                raise DemoImportError(
                    f"{f}: frame is {size[0]}x{size[1]}; frames must be 64x64 (resize them before importing)"
                )
            if mode not in ("RGB", "RGBA"):
                raise DemoImportError(f"{f}: image mode {mode}; frames must be RGB")
            return np.asarray(im.convert("RGB"), np.uint8)
    except (OSError, UnidentifiedImageError) as e:
        raise DemoImportError(f"{f}: not a readable PNG ({e})") from None


# -- plain .npz ----------------------------------------------------------------------------------


def read_npz(src: Path) -> list[Episode]:
    try:
        with np.load(src, allow_pickle=False) as z:
            missing = [k for k in ("frames", "actions", "episode_ends") if k not in z.files]
            if missing:
                raise DemoImportError(
                    f"{src}: missing array(s) {', '.join(missing)}; needs frames, actions, episode_ends"
                )
            frames, actions, ends = z["frames"], z["actions"], z["episode_ends"]
    except (OSError, ValueError, zipfile.BadZipFile) as e:
        raise DemoImportError(f"{src}: not a readable .npz file ({e})") from None
    if frames.dtype != np.uint8 or frames.ndim != 4 or frames.shape[1:] != FRAME_SHAPE:
        raise DemoImportError(f"{src}: frames must be uint8 (T, 64, 64, 3), got {frames.dtype} {frames.shape}")
    t = len(frames)
    if actions.shape != (t,) or not np.issubdtype(actions.dtype, np.integer):
        raise DemoImportError(f"{src}: actions must be integers of shape ({t},), got {actions.dtype} {actions.shape}")
    if t and (actions.min() < 0 or actions.max() >= NUM_ACTIONS):
        raise DemoImportError(f"{src}: actions must lie in 0..{NUM_ACTIONS - 1}")
    if ends.ndim != 1 or not len(ends) or not np.issubdtype(ends.dtype, np.integer):
        raise DemoImportError(
            f"{src}: episode_ends must be a non-empty 1-d integer array, got {ends.dtype} {ends.shape}"
        )
    if ends[0] <= 0 or np.any(np.diff(ends) <= 0) or ends[-1] != t:
        raise DemoImportError(
            f"{src}: episode_ends must be strictly increasing, positive and end at {t} (the frame count)"
        )
    starts = np.concatenate([[0], ends[:-1]])
    return [
        Episode(frames[s:e], actions[s:e].astype(np.int64), True, UNKNOWN_SEED)
        for s, e in zip(starts, ends, strict=True)
    ]
