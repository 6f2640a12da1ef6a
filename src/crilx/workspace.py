"""The run's stateful parts under one roof: a checkpoint is every part's `state_dict`, taken from one list.

Resume then works for a new stateful part by adding it to the workspace, with no change to the checkpoint
code. A checkpoint that lacks a part (saved by another version) is refused in one line instead of half-loaded.
"""

from __future__ import annotations

import random
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any, Protocol

import numpy as np
import torch

from crilx import checkpoint


class Stateful(Protocol):
    def state_dict(self) -> dict[str, Any]: ...

    def load_state_dict(self, state: dict[str, Any]) -> None: ...


class GlobalRng:
    """The process-wide RNGs (torch, NumPy, Python), so a resumed run draws what an uninterrupted one would."""

    def state_dict(self) -> dict[str, Any]:
        return {"torch": torch.get_rng_state(), "numpy": np.random.get_state(), "python": random.getstate()}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        torch.set_rng_state(state["torch"])
        np.random.set_state(state["numpy"])
        random.setstate(state["python"])


class RunClock:
    """Wall seconds of the run across processes: what earlier processes spent plus this one's time so far."""

    def __init__(self) -> None:
        self.prior = 0.0
        self.started = time.perf_counter()

    def seconds(self) -> float:
        return self.prior + time.perf_counter() - self.started

    def state_dict(self) -> dict[str, Any]:
        return {"seconds": self.seconds()}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.prior = float(state["seconds"])


class Value:
    """A plain value kept across a resume (elapsed seconds, the W&B run id), read and written through callables."""

    def __init__(self, get: Callable[[], Any], put: Callable[[Any], None] = lambda v: None) -> None:
        self.get, self.put = get, put

    def state_dict(self) -> dict[str, Any]:
        return {"value": self.get()}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.put(state["value"])


class Workspace:
    """Named stateful parts, saved and loaded in the order given (put the global RNGs last: loading the other
    parts must not draw from them after they are restored)."""

    def __init__(self, digest: str, parts: dict[str, Stateful]) -> None:
        self.digest = digest
        self.parts = parts

    def state_dict(self) -> dict[str, Any]:
        return {"config_digest": self.digest, "parts": {name: p.state_dict() for name, p in self.parts.items()}}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        saved = state.get("parts", {})
        missing = [name for name in self.parts if name not in saved]
        if missing:
            raise checkpoint.CheckpointError(
                f"checkpoint lacks {', '.join(missing)} (saved by another crilx version); remove its checkpoints/ to start over"
            )
        for name, part in self.parts.items():
            part.load_state_dict(saved[name])

    def save(self, folder: Path, stage: int) -> Path:
        return checkpoint.save(folder, stage, self.state_dict())


def peek(folder: Path) -> dict[str, Any] | None:
    """The newest trustworthy checkpoint's contents, before the parts exist (the logger needs its run id first)."""
    return checkpoint.load_latest(folder)
