"""SIGKILL a run after its first stage, run the same command again: it resumes, redoes nothing, ends the same."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import pytest

from conftest import TINY


def _cmd(tmp_path, root):
    return [sys.executable, "-m", "crilx.cli.train", "+method=cril", *TINY, "train.steps=40",
            f"out_root={tmp_path / root}", f"data.root={tmp_path / 'data'}"]


@pytest.mark.slow
def test_sigkill_then_rerun_equals_an_uninterrupted_run(tmp_path):
    env = {**os.environ, "WANDB_MODE": "offline"}
    clean = subprocess.run(_cmd(tmp_path, "clean"), env=env, capture_output=True, text=True, timeout=600)
    assert clean.returncode == 0, clean.stderr[-2000:]

    run_dir = tmp_path / "killed" / "smoke" / "cril" / "seed=0"
    proc = subprocess.Popen(_cmd(tmp_path, "killed"), env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 600
    while not (run_dir / "results.json").exists():  # written right after the stage-1 checkpoint
        assert proc.poll() is None, "the run ended before it could be killed"
        assert time.time() < deadline
        time.sleep(0.05)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    partial = json.loads((run_dir / "results.json").read_text())
    assert partial["status"] == "partial" and len(partial["accuracy"]) == 1

    again = subprocess.run(_cmd(tmp_path, "killed"), env=env, capture_output=True, text=True, timeout=600)
    assert again.returncode == 0, again.stderr[-2000:]
    resumed = json.loads((run_dir / "results.json").read_text())
    reference = json.loads((tmp_path / "clean" / "smoke" / "cril" / "seed=0" / "results.json").read_text())
    assert resumed["status"] == "complete"
    assert resumed["accuracy"] == reference["accuracy"] and resumed["success"] == reference["success"]
    assert [p["accuracy"] for p in resumed["curve"]] == [p["accuracy"] for p in reference["curve"]]
    done = [json.loads(line) for line in (run_dir / "metrics.jsonl").read_text().splitlines()]
    stages = [e["stage"] for e in done if e.get("event") == "stage_done"]
    assert stages.count(0) == 1, "stage 1 was finished before the kill and must not run again"


def _sweep_cmd(tmp_path, root):
    return [sys.executable, "-m", "crilx.cli.train", "+method=finetune,cril", "seed=0,1", *TINY, "train.steps=40",
            "hydra/launcher=joblib", "hydra.launcher.n_jobs=2", f"out_root={tmp_path / root}",
            f"data.root={tmp_path / 'data'}", "-m"]


def _results(root):
    return {p.parent.relative_to(root).as_posix(): json.loads(p.read_text()) for p in root.rglob("results.json")}


@pytest.mark.slow
def test_sigkill_a_joblib_sweep_then_rerun_equals_an_uninterrupted_sweep(tmp_path):
    """The whole process group (launcher and its workers) is killed once one run has finished."""
    env = {**os.environ, "WANDB_MODE": "offline"}
    clean = subprocess.run(_sweep_cmd(tmp_path, "clean"), env=env, capture_output=True, text=True, timeout=900)
    assert clean.returncode == 0, clean.stderr[-2000:]
    reference = _results(tmp_path / "clean" / "smoke")
    assert len(reference) == 4 and all(r["status"] == "complete" for r in reference.values())

    root = tmp_path / "killed" / "smoke"
    proc = subprocess.Popen(_sweep_cmd(tmp_path, "killed"), env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    deadline = time.time() + 900
    while not any(r.get("status") == "complete" for r in _results(root).values()):
        assert proc.poll() is None, "the sweep ended before it could be killed"
        assert time.time() < deadline
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    before = _results(root)
    finished = {k for k, r in before.items() if r["status"] == "complete"}
    assert 0 < len(finished) < 4, "the kill must land mid-sweep"
    logs = {k: (root / k / "metrics.jsonl").read_bytes() for k in finished}

    again = subprocess.run(_sweep_cmd(tmp_path, "killed"), env=env, capture_output=True, text=True, timeout=900)
    assert again.returncode == 0, again.stderr[-2000:]
    after = _results(root)
    assert set(after) == set(reference)
    for key, ref in reference.items():
        assert after[key]["status"] == "complete"
        assert after[key]["accuracy"] == ref["accuracy"] and after[key]["success"] == ref["success"], key
    for key in finished:  # a finished run is skipped, not redone
        assert (root / key / "metrics.jsonl").read_bytes() == logs[key]
