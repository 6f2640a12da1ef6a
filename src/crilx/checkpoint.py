"""Per-stage checkpoints with checksums, so that an interrupted run resumes from its last finished stage."""

from __future__ import annotations

import hashlib
import io
import logging
from pathlib import Path
from typing import Any

import torch

from crilx.io import atomic_write_bytes, atomic_write_text

log = logging.getLogger(__name__)


class CheckpointError(RuntimeError):
    pass


def save(folder: Path, stage: int, payload: dict[str, Any]) -> Path:
    """Write `stage<k>.pt` and its sha256 sidecar (the sidecar last: a checkpoint without one is not trusted)."""
    buf = io.BytesIO()
    torch.save(payload, buf)
    data = buf.getvalue()
    path = atomic_write_bytes(folder / f"stage{stage}.pt", data)
    atomic_write_text(folder / f"stage{stage}.sha256", hashlib.sha256(data).hexdigest() + "\n")
    return path


def load_latest(folder: Path) -> dict[str, Any] | None:
    """The newest checkpoint whose checksum matches; a corrupt one is reported and the one before it used."""
    if not folder.is_dir():
        return None
    stages = sorted((int(p.stem[5:]) for p in folder.glob("stage*.pt") if p.stem[5:].isdigit()), reverse=True)
    for k in stages:
        path, sidecar = folder / f"stage{k}.pt", folder / f"stage{k}.sha256"
        data = path.read_bytes()
        if not sidecar.exists() or sidecar.read_text().strip() != hashlib.sha256(data).hexdigest():
            log.warning("checkpoint %s is corrupt (checksum mismatch); ignoring it and redoing that stage", path)
            continue
        return torch.load(io.BytesIO(data), weights_only=False)
    return None
