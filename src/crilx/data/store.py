"""The on-disk demonstration store: one folder per spec, written atomically, verified on every load.

Layout: `root/<task>/<key>/` with `frames.npy` (T, 64, 64, 3) uint8, `actions.npy` (T,) int64,
`episode_ends.npy` (E,) int64, `seeds.npy` (E,) int64 and `manifest.json`. The key is a digest
of everything that changes the data, so a changed setting never reuses stale demonstrations.
Imported demonstrations use the same layout with source "imported" and are found by task name.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import shutil
import tempfile
import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np
from filelock import FileLock

from crilx.sim.actions import NUM_ACTIONS
from crilx.sim.env import EnvSettings
from crilx.sim.grip import effort
from crilx.sim.rollout import Episode
from crilx.trajectories import FRAME_SHAPE, Trajectories

# bump when the layout changes: it is part of every key, so old stores are then never read as new ones
STORE_FORMAT = 1
SOURCES = ("metaworld", "imported")
ARRAYS = ("frames", "actions", "episode_ends", "seeds")
OPTIONAL_ARRAYS = ("moves",)  # written only when the executed moves differ from the labels (DART collection)
_TASK_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._-]*$")


class StoreError(Exception):
    """A demonstration store problem a user can act on; the message is one line."""


class MissingStoreError(StoreError):
    pass


class CorruptStoreError(StoreError):
    pass


def check_task_name(task: str) -> str:
    """Task names become folder names, so they may not hold path separators or start with a dot."""
    if not _TASK_NAME.match(task):
        raise ValueError(f"invalid task name '{task}': use letters, digits, '.', '_' and '-'")
    return task


@dataclass(frozen=True)
class DemoSpec:
    """Everything that changes a task's demonstrations; `key()` names their folder."""

    task: str
    episodes: int  # successful episodes kept
    seed: int
    env: EnvSettings = field(default_factory=EnvSettings)
    expert_version: str = ""
    source: str = "metaworld"
    dart_noise: float = 0.0  # chance that a collected move is replaced by a random other move (crilx.data.collect)

    def __post_init__(self) -> None:
        check_task_name(self.task)
        if self.source not in SOURCES:
            raise ValueError(f"unknown demonstration source '{self.source}'; known: {', '.join(SOURCES)}")
        if self.episodes < 1:
            raise ValueError(f"a demonstration spec needs at least one episode, got {self.episodes}")
        if not 0.0 <= self.dart_noise < 1.0:
            raise ValueError(f"dart_noise must lie in [0, 1), got {self.dart_noise}")

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)

    @staticmethod
    def from_dict(d: dict[str, Any]) -> DemoSpec:
        return DemoSpec(**{**d, "env": EnvSettings(**d["env"])})

    def key(self) -> str:
        d = self.as_dict()
        if not d["dart_noise"]:
            del d["dart_noise"]  # noise-free specs keep the keys they had before the setting existed
        if not d["env"].get("goal_marker"):
            del d["env"]["goal_marker"]  # so do frames without the goal marker
        if not d["env"].get("object_marker"):
            del d["env"]["object_marker"]  # and without the object marker
        if not d["env"].get("forward_at_reset"):
            del d["env"]["forward_at_reset"]  # and the data whose first frames drew an earlier episode's goal
        # a task whose hand stays open keeps the key it had before the grip setting, under either grip; a closed
        # hand is named by what the data depends on, the effort, not the setting that chose it
        if effort(self.task, d["env"].pop("grip")):
            d["env"]["grip"] = "closed"
        blob = json.dumps({"format": STORE_FORMAT, **d}, sort_keys=True)
        return hashlib.sha256(blob.encode()).hexdigest()[:16]


def _sha256(path: Path) -> str:
    with open(path, "rb") as f:
        return hashlib.file_digest(f, "sha256").hexdigest()


def _versions() -> dict[str, str]:
    out = {}
    for name in ("crilx", "metaworld", "mujoco", "numpy"):
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = "not installed"
    return out


def _save_npy(path: Path, array: np.ndarray) -> None:
    with open(path, "wb") as f:
        np.save(f, array)
        f.flush()
        os.fsync(f.fileno())


def _fsync_dir(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


class DemoStore:
    """Demonstrations under one root folder. Writers hold `lock(spec)`; readers need no lock."""

    def __init__(self, root: str | Path) -> None:
        self.root = Path(root).expanduser()

    # -- paths -------------------------------------------------------------------
    def path(self, spec: DemoSpec) -> Path:
        return self.root / spec.task / spec.key()

    def partial_path(self, spec: DemoSpec) -> Path:
        """Where an unfinished collection keeps its finished attempts (removed once the store is written)."""
        return self.root / spec.task / f"{spec.key()}.partial"

    def lock(self, spec: DemoSpec) -> FileLock:
        (self.root / spec.task).mkdir(parents=True, exist_ok=True)
        return FileLock(str(self.root / spec.task / f"{spec.key()}.lock"))

    # -- reading -----------------------------------------------------------------
    def manifest(self, spec: DemoSpec) -> dict[str, Any]:
        """The manifest as written, without verifying the arrays."""
        return self._read_manifest(self.path(spec), spec)

    def has(self, spec: DemoSpec) -> bool:
        """True when a complete store exists and every array matches its checksum."""
        try:
            self.verify(spec)
        except StoreError:
            return False
        return True

    def verify(self, spec: DemoSpec) -> dict[str, Any]:
        """Check every array against the manifest's sha256; returns the manifest."""
        folder = self.path(spec)
        man = self._read_manifest(folder, spec)
        for name in ARRAYS + tuple(n for n in OPTIONAL_ARRAYS if f"{n}.npy" in man["sha256"]):
            f = folder / f"{name}.npy"
            if not f.is_file():
                raise CorruptStoreError(f"corrupt demonstration store: {f} is missing; delete {folder} to rebuild it")
            if _sha256(f) != man["sha256"].get(f"{name}.npy"):
                raise CorruptStoreError(
                    f"corrupt demonstration store: {f} does not match its checksum (truncated or edited); "
                    f"delete {folder} or collect again to rebuild it"
                )
        return man

    def load(self, spec: DemoSpec, task_id: int = 0) -> Trajectories:
        """The verified demonstrations, frames and actions memory-mapped; every episode gets `task_id`."""
        folder = self.path(spec)
        man = self.verify(spec)
        frames = np.load(folder / "frames.npy", mmap_mode="r")
        actions = np.load(folder / "actions.npy", mmap_mode="r")
        ends = np.load(folder / "episode_ends.npy")
        moves = np.load(folder / "moves.npy", mmap_mode="r") if "moves.npy" in man["sha256"] else None
        if len(frames) != man["frames"] or len(ends) != man["episodes"]:
            raise CorruptStoreError(f"corrupt demonstration store: arrays in {folder} disagree with manifest.json")
        return Trajectories(frames, actions, ends, np.full(len(ends), task_id, np.int64), moves=moves)

    def seeds(self, spec: DemoSpec) -> np.ndarray:
        """(E,) the reset seed of each kept episode (-1 for imported episodes)."""
        return np.load(self.path(spec) / "seeds.npy")

    def _read_manifest(self, folder: Path, spec: DemoSpec | None) -> dict[str, Any]:
        f = folder / "manifest.json"
        if not folder.is_dir():
            raise MissingStoreError(f"no demonstrations at {folder}")
        try:
            man = json.loads(f.read_text())
        except FileNotFoundError:
            raise CorruptStoreError(f"corrupt demonstration store: {f} is missing") from None
        except (json.JSONDecodeError, UnicodeDecodeError):
            raise CorruptStoreError(f"corrupt demonstration store: {f} is not valid JSON") from None
        if not isinstance(man, dict) or not isinstance(man.get("sha256"), dict):
            raise CorruptStoreError(f"corrupt demonstration store: {f} lacks its checksums")
        if spec is not None and man.get("key") != spec.key():
            raise CorruptStoreError(f"corrupt demonstration store: {f} belongs to another spec")
        return man

    # -- writing -----------------------------------------------------------------
    def write(
        self, spec: DemoSpec, episodes: Sequence[Episode], attempted: int | None, extra: dict[str, Any] | None = None
    ) -> Path:
        """Write `episodes` as the store of `spec`, replacing any old one; call with `lock(spec)` held.

        The arrays and manifest are built in a temp folder beside the final one and renamed into
        place, so a reader sees the complete old store, the complete new one, or none.
        `attempted` is how many expert attempts it took (None for imported data).
        """
        if len(episodes) != spec.episodes:
            raise ValueError(f"spec wants {spec.episodes} episodes, got {len(episodes)}")
        final = self.path(spec)
        final.parent.mkdir(parents=True, exist_ok=True)
        for pattern in (f".{final.name}.tmp-*", f".{final.name}.old-*"):  # left by a killed writer; we hold the lock
            for stale in final.parent.glob(pattern):
                shutil.rmtree(stale, ignore_errors=True)
        tmp = Path(tempfile.mkdtemp(dir=final.parent, prefix=f".{final.name}.tmp-"))
        try:
            tmp.chmod(0o755)  # mkdtemp makes it private; the store is meant to be shared
            arrays = {
                "frames": np.concatenate([e.frames for e in episodes]).astype(np.uint8, copy=False),
                "actions": np.concatenate([e.actions for e in episodes]).astype(np.int64, copy=False),
                "episode_ends": np.cumsum([e.length for e in episodes]).astype(np.int64),
                "seeds": np.asarray([e.seed for e in episodes], np.int64),
            }
            if any(e.moves is not None for e in episodes):
                arrays["moves"] = np.concatenate([e.actions if e.moves is None else e.moves for e in episodes]
                                                 ).astype(np.int64, copy=False)
            Trajectories(arrays["frames"], arrays["actions"], arrays["episode_ends"], arrays["seeds"],
                         moves=arrays.get("moves"))  # validates
            for name, arr in arrays.items():
                _save_npy(tmp / f"{name}.npy", arr)
            man = self._manifest(spec, arrays, attempted, extra or {})
            man["sha256"] = {f"{n}.npy": _sha256(tmp / f"{n}.npy") for n in arrays}
            _save_bytes(tmp / "manifest.json", (json.dumps(man, indent=2) + "\n").encode())
            _fsync_dir(tmp)
            self._swap_in(tmp, final)
        except BaseException:
            shutil.rmtree(tmp, ignore_errors=True)
            raise
        return final

    def remove(self, spec: DemoSpec) -> None:
        """Delete a store (atomically: it is renamed away first, then deleted); call with the lock held."""
        folder = self.path(spec)
        if folder.exists():
            trash = folder.parent / f".{folder.name}.old-{os.getpid()}-{time.time_ns()}"
            os.rename(folder, trash)
            shutil.rmtree(trash, ignore_errors=True)

    def _swap_in(self, tmp: Path, final: Path) -> None:
        if final.exists():
            trash = final.parent / f".{final.name}.old-{os.getpid()}-{time.time_ns()}"
            os.rename(final, trash)
            os.rename(tmp, final)
            shutil.rmtree(trash, ignore_errors=True)
        else:
            os.rename(tmp, final)
        _fsync_dir(final.parent)

    def _manifest(
        self, spec: DemoSpec, arrays: dict[str, np.ndarray], attempted: int | None, extra: dict[str, Any]
    ) -> dict[str, Any]:
        lengths = np.diff(np.concatenate([[0], arrays["episode_ends"]]))
        kept = len(lengths)
        renderer = None
        if spec.source == "metaworld":
            renderer = {**asdict(spec.env), "gl_backend": os.environ.get("MUJOCO_GL", "")}
        return {
            "format": STORE_FORMAT,
            "key": spec.key(),
            "spec": spec.as_dict(),
            "task": spec.task,
            "source": spec.source,
            "expert_version": spec.expert_version,
            "episodes": kept,
            "frames": int(len(arrays["frames"])),
            "frame_shape": list(FRAME_SHAPE),
            "seeds": arrays["seeds"].tolist(),
            "renderer": renderer,
            "episodes_attempted": attempted,
            "episodes_failed": None if attempted is None else attempted - kept,
            "expert_success_rate": None if attempted is None else kept / attempted,
            "lengths": {"min": int(lengths.min()), "mean": float(lengths.mean()), "max": int(lengths.max())},
            "action_counts": np.bincount(arrays["actions"], minlength=NUM_ACTIONS).tolist(),
            "perturbed_moves": None if "moves" not in arrays else int((arrays["moves"] != arrays["actions"]).sum()),
            "versions": _versions(),
            "created": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
            **extra,
        }

    # -- imported demonstrations ---------------------------------------------------
    def imported_specs(self, task: str) -> list[DemoSpec]:
        """Specs of the complete imported stores of `task`, oldest first."""
        found = []
        for man_file in sorted((self.root / check_task_name(task)).glob("*/manifest.json")):
            if man_file.parent.name.startswith("."):
                continue
            try:
                man = json.loads(man_file.read_text())
            except (OSError, json.JSONDecodeError, UnicodeDecodeError):
                continue
            if man.get("source") == "imported":
                found.append((man.get("created", ""), man_file.stat().st_mtime, DemoSpec.from_dict(man["spec"])))
        return [spec for *_, spec in sorted(found, key=lambda x: (x[0], x[1]))]

    def imported_spec(self, task: str) -> DemoSpec:
        specs = self.imported_specs(task)
        if not specs:
            raise MissingStoreError(f"no imported demonstrations of task '{task}' under {self.root}")
        return specs[-1]

    def load_imported(self, task: str, task_id: int = 0) -> Trajectories:
        """The latest imported demonstrations of `task`."""
        return self.load(self.imported_spec(task), task_id)

    def imported_tasks(self) -> list[str]:
        if not self.root.is_dir():
            return []
        return sorted(
            d.name
            for d in self.root.iterdir()
            if d.is_dir() and _TASK_NAME.match(d.name) and self.imported_specs(d.name)
        )


def _save_bytes(path: Path, data: bytes) -> None:
    with open(path, "wb") as f:
        f.write(data)
        f.flush()
        os.fsync(f.fileno())
