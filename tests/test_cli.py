"""The console scripts as a user runs them."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

CRILX = [sys.executable, "-m", "crilx.cli.train"]


def _run(args, cwd, **env):
    return subprocess.run(CRILX + args, cwd=cwd, capture_output=True, text=True, timeout=300,
                          env={**os.environ, "WANDB_MODE": "offline", **env})


def test_no_method_exits_2_listing_the_methods(tmp_path):
    r = _run([], tmp_path)
    assert r.returncode == 2
    line = r.stderr.strip()
    assert len(line.splitlines()) == 1 and "+method=" in line and "cril" in line and "rehearsal" in line
    assert "e.g. crilx +method=cril" in line


def test_unknown_method_exits_non_zero(tmp_path):
    r = _run(["+method=dgr2"], tmp_path)
    assert r.returncode != 0 and "dgr2" in r.stderr and "Available options" in r.stderr


@pytest.mark.slow
def test_a_sweep_writes_one_results_file_per_run(tmp_path):
    from conftest import TINY

    args = ["+method=finetune,rehearsal", *TINY, "seed=0,1", f"out_root={tmp_path / 'multirun'}",
            f"data.root={tmp_path / 'data'}", "-m"]
    r = _run(args, tmp_path)
    assert r.returncode == 0, r.stderr[-2000:]
    files = sorted(p.relative_to(tmp_path) for p in (tmp_path / "multirun").rglob("results.json"))
    assert [str(p) for p in files] == [
        "multirun/smoke/finetune/seed=0/results.json", "multirun/smoke/finetune/seed=1/results.json",
        "multirun/smoke/rehearsal/seed=0/results.json", "multirun/smoke/rehearsal/seed=1/results.json"]
    from crilx.machine import describe

    for p in files:
        out = json.loads((tmp_path / p).read_text())
        assert out["status"] == "complete"
        assert out["machine"] == describe()  # every result names the CPU it was measured on


@pytest.mark.slow
def test_worker_pools_start_inside_the_joblib_launcher(tmp_path):
    """Rollout (and collection) pools are spawned from a joblib worker: its 'loky' start method must not leak."""
    from conftest import TINY

    args = ["+method=finetune", *TINY, "eval.episodes=2", "eval.workers=2", f"out_root={tmp_path / 'm'}",
            f"data.root={tmp_path / 'data'}", "seed=0,1", "hydra/launcher=joblib", "hydra.launcher.n_jobs=2", "-m"]
    r = _run(args, tmp_path)  # n_jobs=1 would run in-process; two jobs make joblib start its own workers
    assert r.returncode == 0, r.stderr[-3000:]
    outs = [json.loads(p.read_text()) for p in (tmp_path / "m").rglob("results.json")]
    assert len(outs) == 2 and all(o["status"] == "complete" and len(o["success"]) == 2 for o in outs)


def test_the_done_line_names_final_success_per_task_beside_accuracy(tmp_path):
    from crilx.cli.train import done_line

    out = {"method": "cril", "seed": 3, "success": [[0.4, None], [0.1, 0.9]],
           "accuracy": [[0.8, None], [0.7, 0.9]]}
    line = done_line(out, tmp_path / "results.json")
    assert line.startswith("cril seed=3 done: final success 0.50 (0.10 / 0.90), accuracy 0.800 -> ")
    # a run that evaluated no success (or nothing) still ends with one readable line
    assert "final success" not in done_line({**out, "success": []}, tmp_path)
    assert "accuracy -" in done_line({**out, "success": [], "accuracy": []}, tmp_path)
