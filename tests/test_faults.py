"""Faults: a failed write leaves the previous file intact; a corrupt checkpoint is detected and skipped."""

from __future__ import annotations

import errno
import json
import os

import pytest

from crilx import checkpoint
from crilx.io import atomic_write_json


def test_disk_full_during_a_write_keeps_the_previous_file(tmp_path, monkeypatch):
    path = tmp_path / "results.json"
    atomic_write_json(path, {"good": 1})

    def full(fd):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(os, "fsync", full)
    with pytest.raises(OSError, match="No space left"):
        atomic_write_json(path, {"good": 2})
    assert json.loads(path.read_text()) == {"good": 1}
    assert [p.name for p in tmp_path.iterdir()] == ["results.json"], "no temp file may be left behind"


def test_permission_denied_keeps_the_previous_file(tmp_path, monkeypatch):
    path = tmp_path / "results.json"
    atomic_write_json(path, {"good": 1})

    def denied(src, dst):
        raise PermissionError(errno.EACCES, "Permission denied")

    monkeypatch.setattr(os, "replace", denied)
    with pytest.raises(PermissionError):
        atomic_write_json(path, {"good": 2})
    assert json.loads(path.read_text()) == {"good": 1}
    assert len(list(tmp_path.iterdir())) == 1


def test_a_corrupt_checkpoint_is_detected_and_the_previous_one_used(tmp_path, caplog):
    checkpoint.save(tmp_path, 1, {"stage": 1})
    checkpoint.save(tmp_path, 2, {"stage": 2})
    data = bytearray((tmp_path / "stage2.pt").read_bytes())
    data[len(data) // 2] ^= 0xFF
    (tmp_path / "stage2.pt").write_bytes(bytes(data))
    assert checkpoint.load_latest(tmp_path) == {"stage": 1}
    assert "corrupt" in caplog.text
    (tmp_path / "stage1.pt").write_bytes(b"truncated")
    assert checkpoint.load_latest(tmp_path) is None


def test_nan_metrics_are_never_written_as_results(tmp_path):
    from crilx.run import _check_finite

    with pytest.raises(FloatingPointError, match="non-finite accuracy"):
        _check_finite({"accuracy": [[float("nan")]], "success": None})


def test_a_nan_loss_in_policy_training_recovers(tmp_path):
    import numpy as np
    import torch

    from crilx.models.policy import CNNPolicy
    from crilx.train.augment import AugmentConfig
    from crilx.train.policy_trainer import PolicyTrainer
    from crilx.trajectories import Trajectories

    frames = np.random.default_rng(0).integers(0, 255, (40, 64, 64, 3), dtype=np.uint8)
    data = Trajectories(frames, np.ones(40, np.int64), np.array([20, 40]), np.array([0, 0]))
    policy = CNNPolicy(channels=(4, 4, 4, 4), hidden=(8,))
    trainer = PolicyTrainer(policy, 1e-3, AugmentConfig(), torch.device("cpu"), seed=0)
    calls = {"n": 0}
    forward = policy.forward

    def poisoned(x):
        calls["n"] += 1
        out = forward(x)
        return out * float("nan") if calls["n"] == 3 else out

    policy.forward = poisoned
    trainer.fit(data, 6, 8)
    assert len(trainer.guard.recoveries) == 1
    assert all(torch.isfinite(p).all() for p in policy.parameters())
