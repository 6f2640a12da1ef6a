"""Shared fixtures: configs composed with Hydra's compose API, shrunk to tiny budgets, writing under tmp_path."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
import torch

os.environ.setdefault("WANDB_MODE", "offline")
os.environ.setdefault("WANDB_SILENT", "true")
torch.set_num_threads(1)

TINY = [
    "preset=smoke",
    "task_sequence=synthetic",
    "logger=none",
    "progress=false",
    "threads=1",
    "eval.episodes=1",
    "eval.final_episodes=1",
    "eval.workers=1",
    "train.steps=12",
    "train.curve_every=6",
    "budget.generator_steps=3",
    "budget.generator_batch=8",
    "budget.predictor_steps=3",
    "budget.predictor_batch=8",
    # a narrow CNN of the same shape: the loop, not the paper's capacity, is under test
    "policy.channels=[8,16,16,16]",
    "policy.hidden=[64,32]",
]


def tiny_config(tmp_path: Path, method: str, *extra: str):
    from crilx.config import compose_config

    return compose_config([f"+method={method}", *TINY, f"out_root={tmp_path / 'out'}",
                           f"data.root={tmp_path / 'data'}", *extra])


def run_tiny(tmp_path: Path, method: str, *extra: str) -> dict:
    from crilx.run import train

    cfg = tiny_config(tmp_path, method, *extra)
    return train(cfg, tmp_path / "out" / method)


@pytest.fixture
def tiny(tmp_path):
    return lambda method, *extra: run_tiny(tmp_path, method, *extra)
