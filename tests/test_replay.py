"""CRIL's imagined trajectories end with stop or at the cap; replay diagnostics are written."""

from __future__ import annotations

import numpy as np
import torch

from conftest import run_tiny
from crilx.replay.cril import imagine
from crilx.sim.actions import STOP


class _ScriptedPolicy(torch.nn.Module):
    """Says +x until a frame is bright enough, then stop: lets the test control trajectory lengths."""

    def forward(self, x):
        logits = torch.zeros(len(x), 7)
        bright = x.mean(dim=(1, 2, 3)) > 0.0
        logits[bright, STOP] = 1.0
        logits[~bright, 1] = 1.0
        return logits


class _BrightenPredictor:
    def step(self, frames, actions, task_ids):
        return (frames + 0.25).clamp(-1, 1)


def test_imagined_trajectories_end_with_stop_or_at_the_cap():
    first = np.stack([np.full((64, 64, 3), v, np.uint8) for v in (0, 100, 200)])
    episodes = imagine(first, 0, _ScriptedPolicy(), _BrightenPredictor(), cap=3, device=torch.device("cpu"))
    lengths = [len(a) for _, a in episodes]
    assert lengths == [3, 2, 1]
    for frames, actions in episodes:
        assert frames.dtype == np.uint8 and frames.shape[1:] == (64, 64, 3) and len(frames) == len(actions)
        assert actions[-1] == STOP or len(actions) == 3
    assert episodes[0][1].tolist() == [1, 1, 1]  # reached the cap without stopping


def test_cril_run_writes_its_diagnostics(tmp_path):
    out = run_tiny(tmp_path, "cril")
    diag = tmp_path / "out" / "cril" / "replay"
    assert (diag / "task2" / "first_frames.png").stat().st_size > 0
    assert (diag / "task1" / "predictor_open_loop.json").exists()
    stats = out["replay_stats"][1]
    assert stats["replay_episodes"] == 3 and sum(stats["replay_actions"]) == stats["replay_frames"]
    assert out["memory_bytes"] > 0
