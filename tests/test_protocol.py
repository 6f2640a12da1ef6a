"""The continual protocol, proven from the ledger: no method but rehearsal and joint trains on an earlier task's real data."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import run_tiny
from crilx.stream import ProtocolViolation, TaskStream
from crilx.trajectories import Trajectories

METHODS = ["finetune", "rehearsal", "dgr", "tdgr", "cril", "joint"]


@pytest.mark.parametrize("method", METHODS)
def test_ledger_shows_what_each_method_read(method, tmp_path):
    out = run_tiny(tmp_path, method)
    ledger = out["data_access"]
    train_reads = [a for a in ledger if a["split"] == "train"]
    assert train_reads, "the ledger must record the training reads"
    if out["offline"]:
        assert {a["task"] for a in train_reads} == {0, 1}
        return
    for a in train_reads:
        assert a["task"] == a["stage"], f"{method} read task {a['task']}'s training data in stage {a['stage']}"
    real_replay = [a for a in ledger if a["split"] == "replay" and a["real"]]
    generated = [a for a in ledger if a["split"] == "replay" and not a["real"]]
    if method == "rehearsal":
        assert [(a["stage"], a["task"]) for a in real_replay] == [(1, 0)]
    else:
        assert not real_replay, f"{method} replayed real data"
    if method in ("dgr", "tdgr", "cril"):
        assert [(a["stage"], a["task"]) for a in generated] == [(1, 0)]
        assert generated[0]["episodes"] > 0
    assert all(a["phase"] in ("eval", "diagnostics") for a in ledger if a["split"] == "heldout")


def _stream() -> TaskStream:
    ep = (np.zeros((3, 64, 64, 3), np.uint8), np.array([1, 1, 0]))
    demos = [Trajectories.from_episodes([ep] * 4, 0) for _ in range(2)]
    split = (np.array([0, 1, 2]), np.array([3]))
    return TaskStream(demos, [split, split])


def test_stream_refuses_an_earlier_task_while_training_a_later_one():
    stream = _stream()
    stream.begin_stage(1, [1])
    assert stream.training(1).num_episodes == 3
    with pytest.raises(ProtocolViolation, match="not task 0"):
        stream.training(0)
    assert stream.heldout(0).num_episodes == 1  # evaluation may read every task
    with pytest.raises(ProtocolViolation):
        stream.heldout(0, phase="train")


def test_real_data_disguised_as_replay_is_refused():
    stream = _stream()
    stream.begin_stage(1, [1])
    real = stream.heldout(0)
    with pytest.raises(ProtocolViolation, match="keeps_real_data"):
        stream.record_replay(real, keeps_real_data=False)
    stream.record_replay(real, keeps_real_data=True)
